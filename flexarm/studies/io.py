"""Datasets and files: eigenvalue chunks, merged studies, atomic NetCDF writes.

Every dataset here is an :class:`xarray.Dataset` with ``units`` and ``long_name`` on each
variable and coordinate, written to NetCDF by :func:`write_netcdf` (to a temporary file
beside the target, then renamed, so an interrupted job never leaves a half-written file).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

import flexarm
from flexarm.physics import eigen, modal
from flexarm.regression.files import replacing
from flexarm.studies.recovery import damage

__all__ = ["PARAMETER_LONG_NAMES", "DamagedFileError", "eigen_dataset", "merge_chunks",
           "open_dataset", "write_netcdf"]

PARAMETER_LONG_NAMES = {
    "alpha_m1": "joint mass ratio m1/(rho1 A1 L1)",
    "alpha_m2": "tip mass ratio m2/(rho1 A1 L1)",
    "alpha_M": "mass density ratio rho2 A2/(rho1 A1)",
    "alpha_L": "length ratio L2/L1",
    "chi": "flexural rigidity ratio E2 I2/(E1 I1)",
}

_CONSTANTS = {
    "B2": "link-1 mode constant B2 (B1 = 1, B3 = -B1, B4 = -B2)",
    "C1": "link-2 mode constant C1 (sin)",
    "C2": "link-2 mode constant C2 (cos; C4 = -C2)",
    "C3": "link-2 mode constant C3 (sinh)",
}


def write_netcdf(ds, path):
    """Write ``ds`` to ``path`` atomically (:func:`flexarm.regression.files.replacing`)."""
    with replacing(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4")


def eigen_dataset(grid, *, model, n_modes, start=0, study="", varies=()):
    """Solve one chunk of a grid and return it as a Dataset.

    Parameters
    ----------
    grid : dict
        Parameter name -> 1-D array over the chunk's points (all five parameters).
    model : str
        ``"published"`` or ``"consistent"``.
    n_modes : int
        Number of roots per point.
    start : int
        Global index of the chunk's first point (the ``point`` coordinate).
    study, varies : str, sequence of str
        Recorded as attributes.

    Returns
    -------
    xarray.Dataset
        Dimensions ``point`` and ``mode``; ``beta_bar`` and the mode constants
        ``B2, C1, C2, C3`` as variables; the five parameters as coordinates on ``point``.
    """
    p = {k: np.asarray(grid[k], dtype=float) for k in modal.PARAMETERS}
    beta = eigen.eigenvalues(**p, model=model, n_modes=n_modes)
    if model == "continuum":       # its mode shapes are not the paper's: no constants
        const = np.full(beta.shape + (4,), np.nan)
    else:
        const = modal.mode_constants(beta, *(p[k][:, None] for k in modal.PARAMETERS),
                                     model=model)
    n = beta.shape[0]
    coords = {
        "point": ("point", np.arange(start, start + n), {"long_name": "grid point index",
                                                        "units": "1"}),
        "mode": ("mode", np.arange(1, n_modes + 1), {"long_name": "mode number", "units": "1"}),
    }
    for k in modal.PARAMETERS:
        coords[k] = ("point", p[k], {"long_name": PARAMETER_LONG_NAMES[k], "units": "1"})
    data = {
        "beta_bar": (("point", "mode"), beta,
                     {"long_name": "nondimensional eigenfrequency parameter beta L1",
                      "units": "1"}),
    }
    for i, (name, long_name) in enumerate(_CONSTANTS.items()):
        data[name] = (("point", "mode"), const[..., i], {"long_name": long_name, "units": "1"})
    attrs = {
        "model": model,
        "study": study,
        "varies": " ".join(varies),
        "flexarm_version": flexarm.__version__,
        "source": ("flexarm.physics.continuum.eigenvalues (standard continuum arm)"
                   if model == "continuum"
                   else "flexarm.physics.modal.eigenvalues (paper eqs. 13-14, SPEC.md section 3)"),
    }
    for k in modal.PARAMETERS:
        if k not in varies:
            attrs[f"fixed_{k}"] = float(p[k][0]) if n else float("nan")
    return xr.Dataset(data, coords=coords, attrs=attrs)


class DamagedFileError(OSError):
    """An intermediate file is damaged (truncated, overwritten); the message names it and the
    command that rebuilds it."""


def open_dataset(path):
    """The dataset in the NetCDF file ``path``, loaded into memory and closed.

    A damaged file (truncated, not NetCDF, unreadable) raises :class:`DamagedFileError`
    naming the file and the command that rebuilds it, instead of the HDF5 library's error.
    """
    why = damage(path) if Path(path).is_file() else None
    if why is None:
        try:
            with xr.open_dataset(path) as ds:
                return ds.load()
        except FileNotFoundError:
            raise
        except (OSError, ValueError, RuntimeError, KeyError) as err:
            why = " ".join(str(err).split())
    raise DamagedFileError(f"{path} is damaged ({why}); rebuild it with: snakemake --cores 2 "
                           f"--forcerun {path}")


def merge_chunks(paths):
    """Merge chunk files of one study (any models) into one Dataset with a ``model`` dim."""
    by_model = {}
    for path in paths:
        ds = open_dataset(path)
        by_model.setdefault(ds.attrs["model"], []).append(ds)
    parts = []
    for model in sorted(by_model, key=eigen.ALL_MODELS.index):
        chunks = sorted(by_model[model], key=lambda d: int(d.point[0]))
        ds = xr.concat(chunks, dim="point", data_vars="all", coords="different",
                       compat="equals", join="outer", combine_attrs="drop_conflicts")
        ds.attrs.pop("model", None)
        parts.append(ds.expand_dims(model=[model]))
    out = xr.concat(parts, dim="model", data_vars="all", coords="minimal", compat="equals",
                    join="exact", combine_attrs="drop_conflicts")
    out["model"].attrs.update(long_name="model variant (SPEC section 3)", units="1")
    return out
