"""Datasets behind the report's figures (Figs. 3-7, paper model vs continuum model).

Pure functions: parameters in, an :class:`xarray.Dataset` out, with ``units`` and
``long_name`` on every variable; the workflow writes them to NetCDF and the plots are made
from those files (:mod:`flexarm.plots`).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

import flexarm
from flexarm import fem, modal, shapes, static
from flexarm.io import PARAMETER_LONG_NAMES

__all__ = ["mode_shape_dataset", "static_dataset", "continuum_difference"]


def _attrs(**extra):
    return {"flexarm_version": flexarm.__version__, **extra}


def mode_shape_dataset(grid, *, varies, n_modes=4, n_points=101, model="published"):
    """Mode shapes along the arm for each grid value (Figs. 4-7).

    Parameters
    ----------
    grid : dict
        Parameter name -> 1-D array over the figure's values (all five parameters).
    varies : sequence of str
        The parameters varied together (their common value is the ``value`` coordinate).
    n_modes, n_points : int
        Modes drawn; points per link.
    model : str
        ``"published"`` or ``"consistent"``.

    Returns
    -------
    xarray.Dataset
        ``displacement`` (curve, mode, position) normalised as in :mod:`flexarm.shapes`,
        ``s`` (curve, position) = x / L1 along the arm, ``link`` (position), ``beta_bar``
        (curve, mode), and ``joint`` (curve); ``parameter_value`` (curve) is the varied value = 1, the joint's position.
    """
    p = {k: np.asarray(grid[k], dtype=float) for k in modal.PARAMETERS}
    sh = shapes.arm_shapes(**p, n_modes=n_modes, n_points=n_points, model=model)
    values = p[varies[0]]
    coords = {
        "curve": ("curve", np.arange(len(values)), {"long_name": "curve index", "units": "1"}),
        "parameter_value": ("curve", values, {"long_name": " = ".join(varies) + " (varied)",
                                              "units": "1"}),
        "mode": ("mode", np.arange(1, n_modes + 1), {"long_name": "mode number", "units": "1"}),
        "position": ("position", np.arange(sh.position.shape[-1]),
                     {"long_name": "sample index along the arm", "units": "1"}),
    }
    for k in modal.PARAMETERS:
        coords[k] = ("curve", p[k], {"long_name": PARAMETER_LONG_NAMES[k], "units": "1"})
    data = {
        "displacement": (("curve", "mode", "position"), sh.displacement,
                         {"long_name": "transverse displacement w: W1 on link 1, W1(L1) + W2c "
                                       "on link 2, divided by max |w|, tip positive",
                          "units": "1"}),
        "s": (("curve", "position"), sh.position,
              {"long_name": "position along the arm x / L1 (link 2 from 1 to 1 + alpha_L)",
               "units": "1"}),
        "link": ("position", sh.link, {"long_name": "link number", "units": "1"}),
        "beta_bar": (("curve", "mode"), sh.beta_bar,
                     {"long_name": "nondimensional eigenfrequency parameter beta L1",
                      "units": "1"}),
        "joint": ("curve", np.ones_like(values), {"long_name": "joint position x / L1",
                                                  "units": "1"}),
    }
    return xr.Dataset(data, coords=coords,
                      attrs=_attrs(model=model, varies=" ".join(varies),
                                   source="flexarm.shapes.arm_shapes (SPEC section 4)"))


def _fem_joint_tip(ld, L1, L2, n_elements):
    """Joint and tip deflection [m] of the same problem by the Hermite beam FEM."""
    nodes, w, _ = fem.static_deflection(
        [ld["EI1"], ld["EI2"]], [L1, L2], [n_elements, n_elements],
        distributed_load=[-ld["q1"], -ld["q2"]],
        end_forces=[-ld["m1"] * ld["g"], -ld["m2"] * ld["g"]])
    joint = w[np.argmin(np.abs(nodes - L1))]
    return float(joint), float(w[-1])


def static_dataset(*, beam, cases, alpha_m1=1.0, alpha_m2=1.0, gravity=static.GRAVITY,
                   n_points=101, fem_elements=8):
    """Static deflection of both links under gravity for each rigidity case (Fig. 3).

    Parameters
    ----------
    beam : dict
        ``L1, L2`` [m], ``b, h`` [m], ``rho`` [kg/m^3].
    cases : sequence of dict
        ``label``, ``E1``, ``E2`` [Pa].
    alpha_m1, alpha_m2 : float
        Joint and tip masses as ratios of rho A L1 [-].
    gravity : float
        g [m/s^2].
    n_points : int
        Points per link.
    fem_elements : int
        Hermite elements per link of the finite-element check.

    Returns
    -------
    xarray.Dataset
        ``w`` (case, position) [m] positive upward along ``x`` (position) [m] from the base
        (link 2 from L1 to L1 + L2), ``joint``/``tip`` deflections [m] by the closed form
        and by the FEM, and their relative difference.
    """
    L1, L2 = float(beam["L1"]), float(beam["L2"])
    u = np.linspace(0.0, 1.0, n_points)
    x1, x2 = u * L1, u * L2
    w, joint, tip, fj, ft = [], [], [], [], []
    for case in cases:
        kw = dict(L1=L1, L2=L2, b=beam["b"], h=beam["h"], rho=beam["rho"], E1=case["E1"],
                  E2=case["E2"], alpha_m1=alpha_m1, alpha_m2=alpha_m2, g=gravity)
        w1, w2 = static.deflection(x1, x2, **kw)
        w.append(np.concatenate([w1, w2]))
        j, t = static.joint_and_tip(**kw)
        joint.append(float(j))
        tip.append(float(t))
        ld = static.gravity_loads(**kw)
        ld["g"] = gravity
        a, b = _fem_joint_tip(ld, L1, L2, fem_elements)
        fj.append(a)
        ft.append(b)
    joint, tip, fj, ft = map(np.asarray, (joint, tip, fj, ft))
    labels = [c["label"] for c in cases]
    coords = {
        "case": ("case", labels, {"long_name": "flexural rigidity case"}),
        "x": ("position", np.concatenate([x1, L1 + x2]),
              {"long_name": "distance along the arm from the base", "units": "m"}),
        "link": ("position", np.repeat([1, 2], n_points), {"long_name": "link number",
                                                           "units": "1"}),
        "E1": ("case", [float(c["E1"]) for c in cases], {"long_name": "Young's modulus of link 1",
                                                         "units": "Pa"}),
        "E2": ("case", [float(c["E2"]) for c in cases], {"long_name": "Young's modulus of link 2",
                                                         "units": "Pa"}),
    }
    mm = {"units": "m"}
    data = {
        "w": (("case", "position"), np.asarray(w),
              {"long_name": "static deflection, positive upward", **mm}),
        "joint": ("case", joint, {"long_name": "joint deflection (closed form)", **mm}),
        "tip": ("case", tip, {"long_name": "tip deflection (closed form)", **mm}),
        "joint_fem": ("case", fj, {"long_name": f"joint deflection (FEM, {fem_elements} "
                                                 "Hermite elements per link)", **mm}),
        "tip_fem": ("case", ft, {"long_name": f"tip deflection (FEM, {fem_elements} Hermite "
                                             "elements per link)", **mm}),
        "fem_rel_diff": ("case", np.maximum(np.abs(fj / joint - 1), np.abs(ft / tip - 1)),
                         {"long_name": "max relative difference closed form vs FEM at joint "
                                       "and tip", "units": "1"}),
    }
    attrs = _attrs(alpha_m1=float(alpha_m1), alpha_m2=float(alpha_m2), gravity=float(gravity),
                   source="flexarm.static.deflection (SPEC section 5; paper eq. 24 derived)",
                   **{f"beam_{k}": float(v) for k, v in beam.items()})
    return xr.Dataset(data, coords=coords, attrs=attrs)


def continuum_difference(ds, paper_model="published"):
    """Relative difference of the paper's model from the continuum arm over a study's grid.

    Parameters
    ----------
    ds : xarray.Dataset
        A merged study (:func:`flexarm.io.merge_chunks`) holding ``paper_model`` and
        ``"continuum"`` along ``model``.

    Returns
    -------
    xarray.Dataset
        ``paper``, ``continuum`` (point, mode) and ``relative_difference``
        (paper - continuum) / continuum [-], with the study's parameter coordinates.
    """
    paper = ds.beta_bar.sel(model=paper_model, drop=True)
    cont = ds.beta_bar.sel(model="continuum", drop=True)
    rel = (paper - cont) / cont
    out = xr.Dataset({
        "paper": paper.assign_attrs(long_name=f"beta_bar, paper's model ({paper_model})",
                                    units="1"),
        "continuum": cont.assign_attrs(long_name="beta_bar, standard continuum arm", units="1"),
        "relative_difference": rel.assign_attrs(
            long_name="(paper - continuum) / continuum", units="1"),
    })
    out.attrs = _attrs(varies=ds.attrs.get("varies", ""), paper_model=paper_model)
    return out
