"""Closed-form static deflection of the horizontal two-link arm under gravity (Fig. 3).

SPEC section 5 (paper Sec. 3.2, eqs. 20-24).  Both links are held horizontal and
loaded by gravity; small deflections, linear Euler-Bernoulli theory.

* Link 1 (``0 <= x1 <= L1``) is a cantilever clamped at the base under its own weight
  ``q1 = rho1 A1 g``, a tip force ``P1 = (m1 + m2 + rho2 A2 L2) g`` and a tip moment
  ``M1 = (m2 L2 + rho2 A2 L2^2 / 2) g`` (link 2 and the payload carried at the joint).
* Link 2 (``0 <= x2 <= L2``, measured from the joint) is a cantilever built in at the
  tip of link 1, carrying link 1's tip deflection and slope, under ``q2 = rho2 A2 g``
  and the payload weight ``m2 g`` at its tip.

Sign convention: deflections are positive **upward** (the paper's eq. 20,
``rho1 A1 g + E1 I1 w1'''' = 0``), so gravity gives negative values.  Deflections are
the vertical displacements of the points of the arm, in [m].

Derived closed form (upward positive, ``A_i = b h``, ``I_i = b h^3 / 12``):

    w1(x) = -(rho1 A1 g / (24 E1 I1)) x^4
            + (m1 + m2 + rho1 A1 L1 + rho2 A2 L2) (g / (6 E1 I1)) x^3
            - ((m1 + m2) L1 + m2 L2 + rho1 A1 L1^2/2 + rho2 A2 L2 (L1 + L2/2))
              (g / (2 E1 I1)) x^2

    w2(x) = w1(L1) + w1'(L1) x - (rho2 A2 g / (24 E2 I2)) x^4
            + (m2 + rho2 A2 L2) (g / (6 E2 I2)) x^3
            - (m2 L2 + rho2 A2 L2^2/2) (g / (2 E2 I2)) x^2

Masses: ``m1 = alpha_m1 rho A1 L1`` and ``m2 = alpha_m2 rho A1 L1`` (the paper does
not state them for the static case; SPEC section 5 takes ``alpha_m1 = alpha_m2 = 1``).
:data:`EQ24_DIFFERENCES` states where the printed eq. (24) differs.

Domain
------
Lengths, section, density, moduli and gravity finite and > 0, mass ratios finite and >= 0,
and loads, rigidities and deflections that are finite numbers (checked: an overflow is
refused by name, never returned).  Inside it the closed form is exact (a polynomial in x),
so the result holds to rounding; the Hermite finite elements of :mod:`flexarm.physics.fem`
reproduce it to 1e-12.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "EQ24_DERIVED",
    "EQ24_DIFFERENCES",
    "EQ24_PRINTED",
    "GRAVITY",
    "PAPER_BEAM",
    "RIGIDITY_CASES",
    "cantilever",
    "deflection",
    "gravity_loads",
    "joint_and_tip",
    "section_properties",
]

#: Acceleration due to gravity used by the paper [m/s^2].
GRAVITY = 9.81

#: The paper's beams (Sec. 4.1): lengths L1, L2 [m], width b [m], thickness h [m],
#: density rho [kg/m^3] (both links).
PAPER_BEAM = {"L1": 0.35, "L2": 0.35, "b": 0.03, "h": 0.003, "rho": 7800.0}

#: The three rigidity cases of Fig. 3: name -> (E1, E2) [Pa].
RIGIDITY_CASES = {
    "E1I1 > E2I2": (200e9, 100e9),
    "E1I1 = E2I2": (200e9, 200e9),
    "E1I1 < E2I2": (100e9, 200e9),
}

#: The legible part of eq. (24) as printed (link 1 only; the rest of the printed
#: equation repeats fragments and cannot be read as an expression), LaTeX.
EQ24_PRINTED = (
    r"w_1(x) = \left(-\rho_1 A_1 g / 24 E_1 A_1\right) x^4"
    r" + \left(m_1 + 2 m_2 + \rho_1 A_1 L_1 + 2 \rho_2 A_2 L_2\right)\left(g / 6 E_1 I_1\right) x^3"
    r" - \left((m_1 + 2 m_2) L_1 + m_2 L_2 + \rho_1 A_1 L_1^2"
    r" + \rho_2 A_2 (L_1 - L_2/2)\right)\left(g / 2 E_2 I_2\right) x^2 - \dots"
)

#: The closed form derived here (SPEC section 5), LaTeX, one formula per link; x measured
#: from each link's root.
EQ24_DERIVED = (
    r"w_1(x) = -\frac{\rho_1 A_1 g}{24 E_1 I_1} x^4"
    r" + \left(m_1 + m_2 + \rho_1 A_1 L_1 + \rho_2 A_2 L_2\right)\frac{g}{6 E_1 I_1} x^3"
    r" - \left((m_1 + m_2) L_1 + m_2 L_2 + \frac{\rho_1 A_1 L_1^2}{2}"
    r" + \rho_2 A_2 L_2 \left(L_1 + \frac{L_2}{2}\right)\right)\frac{g}{2 E_1 I_1} x^2",
    r"w_2(x) = w_1(L_1) + w_1'(L_1)\, x - \frac{\rho_2 A_2 g}{24 E_2 I_2} x^4"
    r" + \left(m_2 + \rho_2 A_2 L_2\right)\frac{g}{6 E_2 I_2} x^3"
    r" - \left(m_2 L_2 + \frac{\rho_2 A_2 L_2^2}{2}\right)\frac{g}{2 E_2 I_2} x^2",
)

#: Where the printed eq. (24) differs from the derived form (both positive upward), one
#: item per term; mathematics in $...$ (TeX).
EQ24_DIFFERENCES = (
    r"$x^4$ term: the printed denominator $24 E_1 A_1$ is a typo for $24 E_1 I_1$ "
    r"($E_1 A_1$ makes the term dimensionally wrong).",
    r"$x^3$ term: the printed coefficient $m_1 + 2 m_2 + \rho_1 A_1 L_1 + 2 \rho_2 A_2 L_2$ "
    r"counts the payload $m_2$ and the weight of link 2 twice; the shear at link 1's tip is "
    r"$(m_1 + m_2 + \rho_2 A_2 L_2) g$. The double count matches the printed joint "
    r"condition eq. (21), which adds link 2's root shear $E_2 I_2 w_2'''(0)$ (itself "
    r"$(m_2 + \rho_2 A_2 L_2) g$ by eqs. 22-23) to the lumped weights $(m_1 + m_2) g$ and "
    r"$\rho_2 A_2 g L_2$.",
    r"$x^2$ term: the printed $(m_1 + 2 m_2) L_1$ repeats the double count; "
    r"$\rho_1 A_1 L_1^2$ should be $\rho_1 A_1 L_1^2 / 2$; $\rho_2 A_2 (L_1 - L_2/2)$ is a "
    r"mass, not a moment, where the derived term is $\rho_2 A_2 L_2 (L_1 + L_2/2)$; and the "
    r"denominator $2 E_2 I_2$ should be $2 E_1 I_1$ (link 1's rigidity).",
    r"After these three terms the print repeats fragments such as "
    r"$((m_2 + 2 m_2) L_1 + m_2 L_2 + \dots)(g / 6 E_2 I_2) x^3$ and $(L_2 g / 2 E_2 I_2) x^2$ "
    r"that cannot be assembled into an expression for link 2; the derived link 2 is a "
    r"cantilever built in at link 1's tip (its deflection and slope) under $\rho_2 A_2 g$ "
    r"and $m_2 g$. The printed equation is therefore not evaluated; the derived one is "
    r"checked against a cubic-Hermite finite-element model (agreement at the nodes to "
    r"rounding).",
)


def _positive(**kw):
    out = {}
    for name, value in kw.items():
        arr = np.asarray(value, dtype=float)
        if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
            raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        out[name] = arr
    return out


def _nonnegative(**kw):
    out = {}
    for name, value in kw.items():
        arr = np.asarray(value, dtype=float)
        if not np.all(np.isfinite(arr)) or np.any(arr < 0):
            raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
        out[name] = arr
    return out


def section_properties(b, h):
    """Area and second moment of area of a rectangular section.

    Parameters
    ----------
    b, h : array_like
        Width and thickness (bending across h) [m].

    Returns
    -------
    area : ndarray
        A = b h [m^2].
    second_moment : ndarray
        I = b h^3 / 12 [m^4].
    """
    p = _positive(b=b, h=h)
    return p["b"] * p["h"], p["b"] * p["h"] ** 3 / 12.0


def gravity_loads(
    *,
    L1=PAPER_BEAM["L1"],
    L2=PAPER_BEAM["L2"],
    b=PAPER_BEAM["b"],
    h=PAPER_BEAM["h"],
    rho=PAPER_BEAM["rho"],
    E1=200e9,
    E2=200e9,
    alpha_m1=1.0,
    alpha_m2=1.0,
    g=GRAVITY,
):
    """Rigidities and loads of the static problem (SPEC section 5).

    Parameters
    ----------
    L1, L2 : array_like
        Link lengths [m].
    b, h : array_like
        Section width and thickness, both links [m].
    rho : array_like
        Density, both links [kg/m^3].
    E1, E2 : array_like
        Young's moduli of links 1 and 2 [Pa].
    alpha_m1, alpha_m2 : array_like
        Joint and payload masses as m / (rho A1 L1) [-].
    g : float
        Gravity [m/s^2].

    Returns
    -------
    dict of ndarray
        ``EI1, EI2`` [N m^2]; ``m1, m2`` [kg]; ``q1, q2`` link weights per length
        [N/m]; ``joint_force`` (m1 + m2 + rho2 A2 L2) g [N] and ``joint_moment``
        (m2 L2 + rho2 A2 L2^2 / 2) g [N m] carried by link 1's tip; ``tip_force``
        m2 g [N].  All loads as downward magnitudes.
    """
    p = _positive(L1=L1, L2=L2, rho=rho, E1=E1, E2=E2, g=g)
    p.update(_nonnegative(alpha_m1=alpha_m1, alpha_m2=alpha_m2))
    A, I = section_properties(b, h)
    rA = p["rho"] * A
    m1 = p["alpha_m1"] * rA * p["L1"]
    m2 = p["alpha_m2"] * rA * p["L1"]
    L2, gg = p["L2"], p["g"]
    with np.errstate(over="ignore", invalid="ignore"):
        out = {
            "EI1": p["E1"] * I,
            "EI2": p["E2"] * I,
            "m1": m1,
            "m2": m2,
            "q1": rA * gg,
            "q2": rA * gg,
            "joint_force": (m1 + m2 + rA * L2) * gg,
            "joint_moment": (m2 * L2 + rA * L2**2 / 2) * gg,
            "tip_force": m2 * gg,
        }
    for name, value in out.items():
        _finite_result(name, value)
    return out


def _finite_result(name, value):
    """Refuse an overflowed (or underflowed to 0 rigidity) result: outside the domain."""
    v = np.asarray(value)
    rigidity = name.startswith("EI")
    if not np.all(np.isfinite(v)) or (rigidity and np.any(v <= 0)):
        what = "a finite positive number" if rigidity else "finite"
        raise ValueError(f"{name} is not {what} for these inputs: outside the domain of the "
                         f"static model (flexarm.physics.static)")


def cantilever(
    x, *, length, flexural_rigidity, distributed_load=0.0, tip_force=0.0, tip_moment=0.0
):
    """Deflection and slope of a clamped-free beam under downward loads.

    Parameters
    ----------
    x : array_like
        Distance from the clamp, in [0, length] [m].
    length : array_like
        L [m].
    flexural_rigidity : array_like
        EI [N m^2].
    distributed_load : array_like
        Uniform downward load q [N/m].
    tip_force : array_like
        Downward force P at the free end [N].
    tip_moment : array_like
        Moment M at the free end that bends the beam downward (the moment about the tip
        of loads carried beyond it) [N m].

    Returns
    -------
    deflection : ndarray
        w(x), positive upward [m]:
        ``-(q x^2 (6 L^2 - 4 L x + x^2) / 24 + P x^2 (3 L - x) / 6 + M x^2 / 2) / EI``.
    slope : ndarray
        w'(x) [-]: ``-(q x (3 L^2 - 3 L x + x^2) / 6 + P x (2 L - x) / 2 + M x) / EI``.
    """
    x = np.asarray(x, dtype=float)
    L = np.asarray(length, dtype=float)
    if np.any(x < 0) or np.any(x > L * (1 + 1e-12)):
        raise ValueError("x must lie in [0, length]")
    EI = np.asarray(flexural_rigidity, dtype=float)
    q = np.asarray(distributed_load, dtype=float)
    P = np.asarray(tip_force, dtype=float)
    M = np.asarray(tip_moment, dtype=float)
    w = (
        -(q * x**2 * (6 * L**2 - 4 * L * x + x**2) / 24 + P * x**2 * (3 * L - x) / 6 + M * x**2 / 2)
        / EI
    )
    dw = -(q * x * (3 * L**2 - 3 * L * x + x**2) / 6 + P * x * (2 * L - x) / 2 + M * x) / EI
    return w, dw


def deflection(
    x1,
    x2,
    *,
    L1=PAPER_BEAM["L1"],
    L2=PAPER_BEAM["L2"],
    b=PAPER_BEAM["b"],
    h=PAPER_BEAM["h"],
    rho=PAPER_BEAM["rho"],
    E1=200e9,
    E2=200e9,
    alpha_m1=1.0,
    alpha_m2=1.0,
    g=GRAVITY,
):
    """Static deflection of both links under gravity (SPEC section 5; paper eq. 24).

    Parameters
    ----------
    x1 : array_like
        Positions on link 1 from the base, in [0, L1] [m].
    x2 : array_like
        Positions on link 2 from the joint, in [0, L2] [m].
    L1, L2, b, h, rho, E1, E2, alpha_m1, alpha_m2, g
        As in :func:`gravity_loads`; defaults are the paper's beam with
        E1 = E2 = 200 GPa and alpha_m1 = alpha_m2 = 1.  All broadcast with ``x1`` and
        ``x2`` (use trailing axes, e.g. ``E2=np.array([100e9, 200e9])[:, None]``).

    Returns
    -------
    w1 : ndarray
        Vertical deflection of link 1 at ``x1`` [m], positive upward.
    w2 : ndarray
        Vertical deflection of link 2 at ``x2`` [m], positive upward:
        ``w1(L1) + w1'(L1) x2`` plus link 2's own cantilever bending.

    Notes
    -----
    Closed form in the module docstring; eq. (24) as printed differs
    (:data:`EQ24_DIFFERENCES`).
    """
    ld = gravity_loads(
        L1=L1, L2=L2, b=b, h=h, rho=rho, E1=E1, E2=E2, alpha_m1=alpha_m1, alpha_m2=alpha_m2, g=g
    )
    L1 = np.asarray(L1, dtype=float)
    L2 = np.asarray(L2, dtype=float)
    kw1 = {
        "length": L1,
        "flexural_rigidity": ld["EI1"],
        "distributed_load": ld["q1"],
        "tip_force": ld["joint_force"],
        "tip_moment": ld["joint_moment"],
    }
    x1 = np.asarray(x1, dtype=float)
    x2 = np.asarray(x2, dtype=float)
    if np.any(x1 < 0) or np.any(x1 > L1 * (1 + 1e-12)):
        raise ValueError("x1 must lie in [0, L1]")
    if np.any(x2 < 0) or np.any(x2 > L2 * (1 + 1e-12)):
        raise ValueError("x2 must lie in [0, L2]")
    with np.errstate(over="ignore", invalid="ignore"):
        w1, _ = cantilever(x1, **kw1)
        wj, sj = cantilever(L1, **kw1)
        wb, _ = cantilever(
            x2,
            length=L2,
            flexural_rigidity=ld["EI2"],
            distributed_load=ld["q2"],
            tip_force=ld["tip_force"],
        )
        w2 = wj + sj * x2 + wb
    _finite_result("w1", w1)
    _finite_result("w2", w2)
    return w1, w2


def joint_and_tip(
    *,
    L1=PAPER_BEAM["L1"],
    L2=PAPER_BEAM["L2"],
    b=PAPER_BEAM["b"],
    h=PAPER_BEAM["h"],
    rho=PAPER_BEAM["rho"],
    E1=200e9,
    E2=200e9,
    alpha_m1=1.0,
    alpha_m2=1.0,
    g=GRAVITY,
):
    """Deflection of the joint and of the tip [m], positive upward.

    Parameters as in :func:`deflection`.

    Returns
    -------
    joint : ndarray
        w1(L1) [m].
    tip : ndarray
        w2(L2) [m].
    """
    kw = {"L1": L1, "L2": L2, "b": b, "h": h, "rho": rho, "E1": E1, "E2": E2,
          "alpha_m1": alpha_m1, "alpha_m2": alpha_m2, "g": g}
    w1, w2 = deflection(np.asarray(L1, dtype=float), np.asarray(L2, dtype=float), **kw)
    return w1, w2
