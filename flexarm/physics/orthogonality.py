"""Mass-weighted orthogonality of the mode shapes: the paper's model and the continuum arm.

The paper projects its equations of motion on the first mode and invokes "the orthogonal
property of the mode shapes" for eqs. (31)-(32).  Its boundary-value problem (SPEC
section 3) is not self-adjoint: link 2's field equation carries the inertia of ``W2c``
only (not of the joint's translation), the joint shear lumps link 2's mass and the
payload onto ``W1(1)``, and the payload counts again at the tip.  So its modes need not
be orthogonal in any mass operator.  This module measures it.

In the units ``E1 I1 = rho1 A1 = L1 = 1`` (``Omega^2 = beta_bar^4``), for modes ``i, j``
with link-1 shape ``W1`` on ``x in [0, 1]`` and link-2 shape on ``xi in [0, alpha_L]``:

``physical``
    the kinetic-energy operator of the arm's transverse displacement (the quantity the
    report draws, ``w = W1`` on link 1 and ``w = W1(1) + W2c(xi)`` on link 2)::

        M_ij = int_0^1 W1_i W1_j dx + alpha_M int_0^alpha_L w_i w_j dxi
               + alpha_m1 w_i(1) w_j(1) + alpha_m2 w_i(tip) w_j(tip)

    the continuum arm's modes are orthogonal in it (to rounding);
``paper``
    the operator read off the paper's own equations (link-2 inertia on ``W2c``, link 2's
    mass and the payload lumped at the joint, the payload again at the tip)::

        M_ij = int_0^1 W1_i W1_j dx + alpha_M int_0^alpha_L W2c_i W2c_j dxi
               + (alpha_m1 + alpha_m2 + alpha_M alpha_L) W1_i(1) W1_j(1)
               + alpha_m2 W2c_i(alpha_L) W2c_j(alpha_L)

The result is the matrix of cosines ``M_ij / sqrt(M_ii M_jj)`` [-]: the identity for
orthogonal modes.  Its off-diagonal entries are the relative size of the inertia coupling
between modes ``i`` and ``j`` that a one-mode projection drops.

The continuum arm's shapes come from the null vector of its 8 x 8 boundary-condition
matrix at the roots of :func:`flexarm.physics.continuum.eigenvalues`, written in an
exponential basis (``sin, cos, exp(k (x - L)), exp(-k x)`` per link) so that it stays
well conditioned at high modes.

References
----------
Paper Sec. 3.3 (eqs. 29-33, "orthogonal property"); SPEC.md sections 2-4, 6.
"""

from __future__ import annotations

import numpy as np

from flexarm.physics import continuum, eigen, modal, shapes

__all__ = [
    "MASS_OPERATORS",
    "continuum_shape_coefficients",
    "mass_matrix",
    "cosine_matrix",
    "max_off_diagonal",
]

#: Mass operators of :func:`mass_matrix`, name -> what it is (TeX in $...$).
MASS_OPERATORS = {
    "physical": r"kinetic energy of the arm's transverse displacement (link 2: "
                r"$W_1(1) + W_{2c}$)",
    "paper": r"the paper's equations: link-2 inertia on $W_{2c}$, link 2 and payload lumped at "
             r"the joint, payload again at the tip",
}

_GAUSS_POINTS = 96


def _gauss(n=_GAUSS_POINTS):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


def _basis(z, k, length, order):
    """d^order/dz^order of (sin kz, cos kz, exp(k (z - length)), exp(-k z)), last axis 4."""
    kz = k * z
    ph = order * np.pi / 2
    return np.stack(
        [
            k**order * np.sin(kz + ph),
            k**order * np.cos(kz + ph),
            k**order * np.exp(k * (z - length)),
            (-k) ** order * np.exp(-kz),
        ],
        -1,
    )


def _continuum_matrix(bb, am1, am2, aM, aL, chi):
    """8 x 8 boundary and joint conditions of the continuum arm (exponential basis)."""
    k = (aM / chi) ** 0.25 * bb
    z = np.zeros(4)

    def b1(x, n):
        return _basis(x, bb, 1.0, n)

    def b2(x, n):
        return _basis(x, k, aL, n)

    rows = [
        np.r_[b1(0.0, 0), z],  # W1(0) = 0
        np.r_[b1(0.0, 1), z],  # W1'(0) = 0
        np.r_[b1(1.0, 0), -b2(0.0, 0)],  # deflection continuity
        np.r_[b1(1.0, 1), -b2(0.0, 1)],  # slope continuity (rigid joint)
        np.r_[b1(1.0, 2), -chi * b2(0.0, 2)],  # moment continuity
        np.r_[b1(1.0, 3) + am1 * bb**4 * b1(1.0, 0), -chi * b2(0.0, 3)],  # joint shear, m1
        np.r_[z, b2(aL, 2)],  # tip moment
        np.r_[z, chi * b2(aL, 3) + am2 * bb**4 * b2(aL, 0)],  # tip shear, m2
    ]
    return np.array(rows)


def continuum_shape_coefficients(beta_bar, alpha_m1=1.0, alpha_m2=1.0, alpha_M=1.0,
                                 alpha_L=1.0, chi=1.0):
    """Shape coefficients of the continuum arm at its roots (scalar parameters).

    Parameters
    ----------
    beta_bar : array_like
        Roots of :func:`flexarm.physics.continuum.eigenvalues` [-], 1-D.
    alpha_m1, alpha_m2, alpha_M, alpha_L, chi : float
        The paper's nondimensional parameters (eq. 12) [-].

    Returns
    -------
    ndarray
        Shape ``(n, 8)``: link 1 on ``(sin bb x, cos bb x, exp(bb (x - 1)), exp(-bb x))``,
        link 2 (absolute displacement) on the same functions of ``k xi``, ``k = mu bb``,
        ``xi`` from the joint; each row the null vector of the 8 x 8 conditions.
    """
    out = []
    for bb in np.atleast_1d(np.asarray(beta_bar, dtype=float)):
        a = _continuum_matrix(float(bb), alpha_m1, alpha_m2, alpha_M, alpha_L, chi)
        _, _, vh = np.linalg.svd(a)
        out.append(vh[-1])
    return np.array(out)


def _paper_fields(p, n_modes, model, x):
    bb = modal.eigenvalues(**p, model=model, n_modes=n_modes)
    const = modal.mode_constants(bb, **p, model=model)
    B2, C1, C2, C3 = (const[:, i, None] for i in range(4))
    mu = (p["alpha_M"] / p["chi"]) ** 0.25
    aL = p["alpha_L"]
    b = bb[:, None]
    W1 = shapes.link1_shape(x, b, B2)
    W2c = shapes.link2_shape_c(aL * x, b, C1, C2, C3, mu)
    joint = shapes.link1_shape(1.0, b, B2)[:, 0]
    tip_c = shapes.link2_shape_c(aL, b, C1, C2, C3, mu)[:, 0]
    return bb, W1, W2c, joint, tip_c


def _continuum_fields(p, n_modes, x):
    bb = continuum.eigenvalues(**p, n_modes=n_modes).reshape(-1)
    coef = continuum_shape_coefficients(bb, **p)
    aL = p["alpha_L"]
    k = (p["alpha_M"] / p["chi"]) ** 0.25 * bb
    W1 = np.einsum("mpc,mc->mp", _basis(x[None, :], bb[:, None], 1.0, 0), coef[:, :4])
    w2 = np.einsum("mpc,mc->mp", _basis(aL * x[None, :], k[:, None], aL, 0), coef[:, 4:])
    joint = np.einsum("mc,mc->m", _basis(np.ones(1), bb[:, None], 1.0, 0)[:, 0], coef[:, :4])
    tip = np.einsum("mc,mc->m", _basis(np.full(1, aL), k[:, None], aL, 0)[:, 0], coef[:, 4:])
    return bb, W1, w2, joint, tip


def mass_matrix(*, model="published", operator="physical", n_modes=4, alpha_m1=1.0,
                alpha_m2=1.0, alpha_M=1.0, alpha_L=1.0, chi=1.0):
    """Mass matrix of the first ``n_modes`` modes in a mass operator (module docstring).

    Parameters
    ----------
    model : {"published", "consistent", "continuum"}
        Whose modes: the paper's determinant (either variant) or the continuum arm.
    operator : {"physical", "paper"}
        The mass operator (:data:`MASS_OPERATORS`); ``"paper"`` is defined for the
        paper's models only.
    n_modes : int
        Number of modes.
    alpha_m1, alpha_m2, alpha_M, alpha_L, chi : float
        The paper's nondimensional parameters (eq. 12) [-], scalars.

    Returns
    -------
    (ndarray, ndarray)
        ``beta_bar`` (n,) and ``M`` (n, n) [-], by Gauss-Legendre quadrature.
    """
    if operator not in MASS_OPERATORS:
        raise ValueError(f"operator must be one of {', '.join(MASS_OPERATORS)}; got {operator!r}")
    if model not in eigen.ALL_MODELS:
        raise ValueError(f"model must be one of {', '.join(eigen.ALL_MODELS)}; got {model!r}")
    if model == "continuum" and operator != "physical":
        raise ValueError("the continuum arm has one mass operator: operator='physical'")
    p = modal.validate_parameters(alpha_m1=alpha_m1, alpha_m2=alpha_m2, alpha_M=alpha_M,
                                  alpha_L=alpha_L, chi=chi)
    p = {k: float(v) for k, v in p.items()}
    x, w = _gauss()
    am1, am2, aM, aL = p["alpha_m1"], p["alpha_m2"], p["alpha_M"], p["alpha_L"]
    if model == "continuum":
        bb, W1, w2, joint, tip = _continuum_fields(p, n_modes, x)
        lumped_joint, link2, tip_field = am1, w2, tip
    else:
        bb, W1, W2c, joint, tip_c = _paper_fields(p, n_modes, model, x)
        if operator == "physical":
            lumped_joint, link2, tip_field = am1, joint[:, None] + W2c, joint + tip_c
        else:
            lumped_joint, link2, tip_field = am1 + am2 + aM * aL, W2c, tip_c
    M = ((W1 * w) @ W1.T + aM * aL * (link2 * w) @ link2.T
         + lumped_joint * np.outer(joint, joint) + am2 * np.outer(tip_field, tip_field))
    return bb, M


def cosine_matrix(M):
    """``M_ij / sqrt(M_ii M_jj)`` [-] of a mass matrix (1 on the diagonal)."""
    M = np.asarray(M, dtype=float)
    d = np.sqrt(np.diag(M))
    return M / np.outer(d, d)


def max_off_diagonal(C):
    """Largest ``|C_ij|``, ``i != j`` [-]."""
    C = np.asarray(C, dtype=float)
    return float(np.max(np.abs(C - np.diag(np.diag(C)))))
