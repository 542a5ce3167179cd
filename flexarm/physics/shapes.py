"""Mode shapes of the paper's two-link arm along the whole arm, and their conditions.

From the roots ``beta_bar_n`` (:func:`flexarm.physics.modal.eigenvalues`) and the mode constants
(:func:`flexarm.physics.modal.mode_constants`, ``B1 = 1``), in the nondimensional coordinate
``x_bar = x / L1`` of each link (SPEC sections 2 and 4; paper eqs. 10-11):

    link 1, 0 <= x_bar <= 1:
        W1(x_bar)  = sin(bb x_bar) - sinh(bb x_bar) + B2 (cos(bb x_bar) - cosh(bb x_bar))
    link 2, 0 <= xi <= alpha_L (xi = distance from the joint / L1):
        W2c(xi) = C1 sin(k xi) + C2 cos(k xi) + C3 sinh(k xi) - C2 cosh(k xi),  k = mu bb
        W2(xi)  = W2c(xi) - W1'(1) xi

with ``bb = beta_bar``, ``mu = (alpha_M / chi)^(1/4)``, derivatives with respect to
``x_bar`` (or ``xi``).  ``W2c`` is the deflection of link 2 relative to the extension of
link 1, ``W2`` relative to the link-2 frame rotated by the joint slope.

What is drawn
-------------
:func:`arm_shapes` returns the transverse displacement of the arm, in the direction
normal to the undeformed (straight) arm:

    w(s) = W1(s)                  on link 1,  s = x_bar in [0, 1]
    w(s) = W1(1) + W2c(s - 1)     on link 2,  s in [1, 1 + alpha_L]

(SPEC section 4).  Normalisation: each mode is divided by its largest ``|w|`` over the
arm (taken on a uniform grid of :data:`NORMALISATION_POINTS` points per link, so the
largest drawn value is 1 to within ~1e-5), with the sign chosen so that the tip
displacement ``w(1 + alpha_L)`` is positive.  In a family of curves (one parameter
varied) the tip rule can flip a curve whose tip is near a node against its neighbours:
:func:`align_signs` chooses the signs so that each mode's curves are continuous in the
varied parameter instead.

Boundary and joint conditions
-----------------------------
:func:`condition_residuals` evaluates every condition of the paper's boundary-value
problem (SPEC section 3) from the shapes' analytic derivatives, written from the
physical statement, not from the matrix K.  In the units ``E1 I1 = rho1 A1 = L1 = 1``
(``Omega^2 = bb^4``), ``e = 1`` for ``"published"`` and ``e = chi`` for
``"consistent"``:

==================  =================================================================
``base_deflection``  W1(0) = 0
``base_slope``       W1'(0) = 0
``joint_deflection`` W2(0) = 0  (link-2 frame; equivalently W2c(0) = 0)
``joint_slope``      W2'(0) = 0, i.e. W2c'(0) = W1'(1)  (slope continuity)
``joint_shear``      W1'''(1) - e W2c'''(0) + (alpha_m1 + alpha_m2 + alpha_M alpha_L)
                     bb^4 W1(1) = 0  (joint mass, payload and link-2 mass lumped)
``joint_moment``     W1''(1) = bb^4 [alpha_M int_0^alpha_L xi W2c dxi
                     + alpha_m2 alpha_L W2c(alpha_L)]  (inertia moment of link 2 and
                     payload about the joint; the integral by Gauss-Legendre quadrature)
``tip_moment``       W2''(alpha_L) = 0
``tip_shear``        chi W2c'''(alpha_L) + alpha_m2 bb^4 W2c(alpha_L) = 0
``link1_equation``   W1'''' - bb^4 W1 = 0  (at a few interior points)
``link2_equation``   chi W2c'''' - alpha_M bb^4 W2c = 0
==================  =================================================================

Each residual is divided by the sum of the absolute values of its terms plus
``k^n max|W|`` (``k`` the link's wavenumber ``bb`` or ``mu bb``, ``n`` the condition's
derivative order, ``max|W|`` the largest deflection of either link): a relative
residual [-] that stays meaningful when a term vanishes (e.g. ``alpha_m2 = 0``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from flexarm.physics import modal

__all__ = [
    "NORMALISATION_POINTS",
    "ArmShapes",
    "arm_shapes",
    "align_signs",
    "condition_residuals",
    "link1_shape",
    "link2_shape",
    "link2_shape_c",
]

#: Points per link of the grid on which the largest |w| is taken for normalisation.
NORMALISATION_POINTS = 2001

_GAUSS_POINTS = 64


class ArmShapes(NamedTuple):
    """Mode shapes drawn along the arm.

    Attributes
    ----------
    position : ndarray
        s = x / L1 along the arm, shape ``params + (2 n_points,)`` [-]: link 1 on
        [0, 1] then link 2 on [1, 1 + alpha_L] (the joint appears twice, once per link).
    displacement : ndarray
        Normalised transverse displacement w(s), shape ``params + (n_modes, 2 n_points)``
        [-] (module docstring).
    link : ndarray of int
        1 or 2 for each position, shape ``(2 n_points,)``.
    beta_bar : ndarray
        The roots, shape ``params + (n_modes,)`` [-].
    scale : ndarray
        Factor applied to the ``B1 = 1`` shape, shape ``params + (n_modes,)`` [-].
    """

    position: np.ndarray
    displacement: np.ndarray
    link: np.ndarray
    beta_bar: np.ndarray
    scale: np.ndarray


def _trig_hyp(coef, k, x, order):
    """d^order/dx^order of a sin + b cos + c sinh + d cosh at (k x); coef (..., 4)."""
    a, b, c, d = (coef[..., i] for i in range(4))
    kx = k * x
    ph = order * np.pi / 2
    s = np.sin(kx + ph)
    co = np.cos(kx + ph)
    sh, ch = np.sinh(kx), np.cosh(kx)
    if order % 2:
        sh, ch = ch, sh
    return k**order * (a * s + b * co + c * sh + d * ch)


def link1_shape(x_bar, beta_bar, B2, order=0):
    """Link-1 eigenfunction W1 or its derivative (paper eq. 10 with B1 = 1, SPEC 2).

    Parameters
    ----------
    x_bar : array_like
        x / L1 on link 1, in [0, 1] [-].
    beta_bar, B2 : array_like
        Root and mode constant [-]; broadcast with ``x_bar``.
    order : int
        Derivative order with respect to ``x_bar`` (0 to 4).

    Returns
    -------
    ndarray
        ``d^order W1 / d x_bar^order`` [-].
    """
    x, bb, B2 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x_bar, beta_bar, B2)))
    coef = np.stack([np.ones_like(B2), B2, -np.ones_like(B2), -B2], -1)
    return _trig_hyp(coef, bb, x, order)


def link2_shape_c(xi, beta_bar, C1, C2, C3, mu, order=0):
    """Link-2 eigenfunction W2c relative to link 1's extension (eq. 11, SPEC 2).

    Parameters
    ----------
    xi : array_like
        Distance from the joint / L1, in [0, alpha_L] [-].
    beta_bar, C1, C2, C3 : array_like
        Root and mode constants (C4 = -C2) [-].
    mu : array_like
        (alpha_M / chi)^(1/4) [-].
    order : int
        Derivative order with respect to ``xi``.

    Returns
    -------
    ndarray
        ``d^order W2c / d xi^order`` [-].
    """
    xi, bb, C1, C2, C3, mu = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (xi, beta_bar, C1, C2, C3, mu))
    )
    coef = np.stack([C1, C2, C3, -C2], -1)
    return _trig_hyp(coef, mu * bb, xi, order)


def link2_shape(xi, beta_bar, B2, C1, C2, C3, mu, order=0):
    """Link-2 eigenfunction W2 = W2c - W1'(1) xi in the rotated link-2 frame (eq. 11).

    Parameters as :func:`link2_shape_c`, plus ``B2`` for ``W1'(1)``.
    """
    w = link2_shape_c(xi, beta_bar, C1, C2, C3, mu, order)
    if order > 1:
        return w
    slope = link1_shape(1.0, beta_bar, B2, order=1)
    return w - slope * (np.asarray(xi, dtype=float) if order == 0 else 1.0)


def _roots_and_constants(
    alpha_m1, alpha_m2, alpha_M, alpha_L, chi, n_modes, model, beta_bar=None
):
    p = modal.validate_parameters(
        alpha_m1=alpha_m1, alpha_m2=alpha_m2, alpha_M=alpha_M, alpha_L=alpha_L, chi=chi
    )
    if beta_bar is None:
        bb = modal.eigenvalues(**p, model=model, n_modes=n_modes)
    else:
        shape = np.broadcast_shapes(*(v.shape for v in p.values()))
        bb = np.asarray(beta_bar, dtype=float)
        bb = np.broadcast_to(bb, shape + bb.shape[-1:])
    e = {k: v[..., None] for k, v in p.items()}
    const = modal.mode_constants(bb, **e, model=model)
    mu = (e["alpha_M"] / e["chi"]) ** 0.25
    return p, e, bb, const, mu


def _arm_displacement(s1, xi, bb, const, mu):
    """Unnormalised w on link 1 (s1) and link 2 (xi); trailing position axis."""
    B2, C1, C2, C3 = (const[..., i, None] for i in range(4))
    bbx = bb[..., None]
    w1 = link1_shape(s1, bbx, B2)
    w2 = link1_shape(1.0, bbx, B2) + link2_shape_c(xi, bbx, C1, C2, C3, mu[..., None])
    return w1, w2


def arm_shapes(
    alpha_m1=1.0,
    alpha_m2=1.0,
    alpha_M=1.0,
    alpha_L=1.0,
    chi=1.0,
    *,
    n_modes=4,
    n_points=101,
    model="published",
):
    """Normalised mode shapes of the paper's arm along its whole length (Figs. 4-7).

    Parameters
    ----------
    alpha_m1, alpha_m2, alpha_M, alpha_L, chi : array_like
        The paper's nondimensional parameters (eq. 12) [-]; broadcast together.
    n_modes : int
        Number of modes.
    n_points : int
        Points per link (>= 2), uniform in x on each link.
    model : {"published", "consistent"}
        Variant of the paper's determinant (SPEC section 3).

    Returns
    -------
    ArmShapes
        Positions, displacements ``params + (mode, position)`` and roots; the drawn
        quantity is ``w = W1`` on link 1 and ``W1(1) + W2c`` on link 2, divided by the
        largest ``|w|`` on the arm and signed so that the tip is positive (module
        docstring).
    """
    n_points = int(n_points)
    if n_points < 2:
        raise ValueError(f"n_points must be >= 2, got {n_points}")
    p, e, bb, const, mu = _roots_and_constants(
        alpha_m1, alpha_m2, alpha_M, alpha_L, chi, n_modes, model
    )
    aL = e["alpha_L"][..., None]  # params + (1, 1)
    u = np.linspace(0.0, 1.0, n_points)
    g = np.linspace(0.0, 1.0, NORMALISATION_POINTS)
    w1, w2 = _arm_displacement(u, aL * u, bb, const, mu)
    g1, g2 = _arm_displacement(g, aL * g, bb, const, mu)
    peak = np.maximum(np.abs(g1).max(-1), np.abs(g2).max(-1))
    tip = g2[..., -1]
    scale = np.where(tip < 0, -1.0, 1.0) / peak
    disp = np.concatenate([w1, w2], -1) * scale[..., None]
    shape = np.broadcast_shapes(*(v.shape for v in p.values()))
    position = np.concatenate(
        [
            np.broadcast_to(u, shape + (n_points,)),
            1.0 + np.broadcast_to(aL[..., 0] * u, shape + (n_points,)),
        ],
        -1,
    )
    link = np.repeat([1, 2], n_points)
    return ArmShapes(position, disp, link, bb, scale)


def align_signs(displacement, order=None):
    """Signs (+-1) that make the curves of one family continuous in the varied parameter.

    Parameters
    ----------
    displacement : array_like
        Shape ``(curve, mode, position)``: one curve per value of the varied parameter,
        sampled at the same relative positions along the arm (e.g. :func:`arm_shapes`:
        ``n_points`` evenly spaced points per link).
    order : array_like of int, optional
        The curves in increasing order of the varied parameter (default: as given).

    Returns
    -------
    ndarray
        Shape ``(curve, mode)``: multiply each curve by its sign.

    Notes
    -----
    For each mode the anchor is the curve with the largest ``|w(tip)|`` (where the tip
    rule is least ambiguous); it keeps its tip positive.  Walking away from the anchor in
    parameter order, each curve takes the sign that makes its overlap with the curve
    before it, ``sum_s w_i(s) w_j(s)`` over the samples, positive (the overlap of the
    per-link evenly sampled curves, a discrete inner product along the arm).  A curve's
    sign therefore never depends on how close its own tip is to a node.
    """
    w = np.asarray(displacement, dtype=float)
    if w.ndim != 3:
        raise ValueError(f"displacement must have shape (curve, mode, position), got {w.shape}")
    n_curves, n_modes, _ = w.shape
    order = np.arange(n_curves) if order is None else np.asarray(order, dtype=int)
    if sorted(order.tolist()) != list(range(n_curves)):
        raise ValueError(f"order must be a permutation of range({n_curves}), got {order!r}")
    signs = np.ones((n_curves, n_modes))
    for m in range(n_modes):
        tips = w[order, m, -1]
        a = int(np.argmax(np.abs(tips)))
        signs[order[a], m] = 1.0 if tips[a] >= 0 else -1.0
        for step in (+1, -1):
            for r in range(a + step, n_curves if step > 0 else -1, step):
                i, j = order[r], order[r - step]
                overlap = float(np.dot(w[i, m], w[j, m] * signs[j, m]))
                signs[i, m] = 1.0 if overlap >= 0 else -1.0
    return signs


def condition_residuals(
    alpha_m1=1.0,
    alpha_m2=1.0,
    alpha_M=1.0,
    alpha_L=1.0,
    chi=1.0,
    *,
    n_modes=6,
    model="published",
    conditions=None,
    beta_bar=None,
):
    """Relative residuals of each boundary, joint and field condition at the roots.

    Parameters
    ----------
    alpha_m1, alpha_m2, alpha_M, alpha_L, chi : array_like
        The paper's nondimensional parameters (eq. 12) [-].
    n_modes : int
        Number of modes.
    model : {"published", "consistent"}
        Variant (SPEC section 3) whose roots and mode constants are evaluated.
    conditions : {"published", "consistent"}, optional
        Variant whose conditions are checked (default: ``model``): the joint shear takes
        link 2's shear as ``W2c'''(0)`` (published, e = 1) or ``chi W2c'''(0)``
        (consistent).  Crossing the two shows that the residuals discriminate.
    beta_bar : array_like, optional
        Evaluate at these values (``params + (n_modes,)``) instead of the roots, with
        the mode constants of the least singular direction of K (to test that the
        residuals detect a value that is not a root).

    Returns
    -------
    dict of ndarray
        Condition name -> relative residual [-], shape ``params + (n_modes,)``; the
        conditions and their scaling are listed in the module docstring.  All vanish
        (to the accuracy of the roots) for a correct solution.
    """
    conditions = model if conditions is None else conditions
    if conditions not in modal.MODELS:
        raise ValueError(
            f"conditions must be one of {', '.join(modal.MODELS)}; got {conditions!r}"
        )
    _p, e, bb, const, mu = _roots_and_constants(
        alpha_m1, alpha_m2, alpha_M, alpha_L, chi, n_modes, model, beta_bar
    )
    am1, am2, aM, aL, chi = (e[k] for k in modal.PARAMETERS)
    B2, C1, C2, C3 = (const[..., i] for i in range(4))
    ecoup = np.ones_like(chi) if conditions == "published" else chi
    k2 = mu * bb

    def W1(x, n):
        return link1_shape(x, bb, B2, n)

    def W2c(x, n):
        return link2_shape_c(x, bb, C1, C2, C3, mu, n)

    def W2(x, n):
        return link2_shape(x, bb, B2, C1, C2, C3, mu, n)

    # Scales for one-term conditions: k^n max|W| on a grid.
    g = np.linspace(0.0, 1.0, 201)[:, None, None]
    gshape = (-1,) + (1,) * bb.ndim
    g = g.reshape(gshape)
    m1 = np.abs(link1_shape(g, bb, B2)).max(0)
    m2 = np.abs(link2_shape_c(g * aL, bb, C1, C2, C3, mu)).max(0)
    wmax = np.maximum(m1, m2)

    def rel(*terms, scale):
        return sum(terms) / (sum(np.abs(t) for t in terms) + scale * wmax)

    w4 = bb**4
    # Gauss-Legendre quadrature of int_0^aL xi W2c dxi (independent of K's closed form).
    t, wq = np.polynomial.legendre.leggauss(_GAUSS_POINTS)
    t = ((t + 1) / 2).reshape(gshape)
    wq = (wq / 2).reshape(gshape)
    xi = t * aL
    first_moment = (wq * xi * W2c(xi, 0)).sum(0) * aL

    Sa = am1 + am2 + aM * aL
    inner = np.array([0.25, 0.5, 0.8]).reshape(gshape)
    res = {
        "base_deflection": rel(W1(0.0, 0), scale=1.0),
        "base_slope": rel(W1(0.0, 1), scale=bb),
        "joint_deflection": rel(W2(0.0, 0), scale=1.0),
        "joint_slope": rel(W2c(0.0, 1), -W1(1.0, 1), scale=np.maximum(bb, k2)),
        "joint_shear": rel(W1(1.0, 3), -ecoup * W2c(0.0, 3), Sa * w4 * W1(1.0, 0), scale=bb**3),
        "joint_moment": rel(
            W1(1.0, 2), -w4 * aM * first_moment, -w4 * am2 * aL * W2c(aL, 0), scale=bb**2
        ),
        "tip_moment": rel(W2(aL, 2), scale=k2**2),
        "tip_shear": rel(chi * W2c(aL, 3), am2 * w4 * W2c(aL, 0), scale=chi * k2**3),
        "link1_equation": np.abs(rel(W1(inner, 4), -w4 * W1(inner, 0), scale=w4)).max(0),
        "link2_equation": np.abs(
            rel(chi * W2c(inner * aL, 4), -aM * w4 * W2c(inner * aL, 0), scale=chi * k2**4)
        ).max(0),
    }
    return res
