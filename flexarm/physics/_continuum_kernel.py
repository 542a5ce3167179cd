"""Compiled kernel of :func:`flexarm.physics.continuum.eigenvalues` (numba).

The method of :mod:`flexarm.physics.continuum` (its module docstring), point by point:
one evaluation at a trial ``beta_bar`` builds the arm's 4x4 dynamic stiffness from the
member functions (Taylor series below ``lambda = 1``, the forms divided by cosh above),
and gives both the Wittrick-Williams count ``J0(lambda_1) + J0(lambda_2) + s{K}`` (the
negative pivots of Gaussian elimination without interchanges) and the pole-free
frequency function ``det K * prod Delta_i (1 + lambda_i^-4) / cosh(lambda_i)`` (``det K``
by elimination with partial pivoting, as numpy's).  The roots are taken in order: root k
is isolated between a point counted ``k - 1`` (the upper end of root k-1's final
bracket, or Dunkerley's bound for the first) and one counted ``k`` (the lowest point
counted ``>= k`` seen so far, or found by doubling a step of the mean root spacing),
bisecting on the count only while the bracket holds more than one root; then
Chandrupatla's method on the frequency function polishes it to
``_XATOL + 4 eps beta_bar``.  The count is exact on :data:`continuum.DOMAIN`, so no root
can be missed, however close.

No ``fastmath``, no threads: reproducible bit for bit.  Cached on disk like
:mod:`flexarm.physics._modal_kernel` (:mod:`flexarm.physics._compiled`).
"""

from __future__ import annotations

import math

import numpy as np

from flexarm.physics._compiled import jit as _jit

__all__ = ["STATUS", "solve"]

STATUS = {
    0: "ok",
    1: "a root below the Dunkerley bound",
    2: "no upper bound of the roots found",
    3: "the count did not isolate a root",
}


@_jit
def _horner4(tab, row, x):
    """Series ``row`` of ``tab`` (p0, n, coefficients in x^4 ...) at x."""
    p0 = int(tab[row, 0])
    n = int(tab[row, 1])
    z = (x * x) * (x * x)
    acc = tab[row, 2 + n - 1]
    for i in range(n - 2, -1, -1):
        acc = acc * z + tab[row, 2 + i]
    return acc * x**p0 if p0 else acc


@_jit
def _member(lam, tab, below):
    """F11, F12, F13, F14, F22, F24 and clamped of one member at lam."""
    if lam < below:
        d = _horner4(tab, 6, lam)
        inv_d = 1.0 / d
        l4 = (lam * lam) * (lam * lam)
        return (_horner4(tab, 0, lam) * inv_d, _horner4(tab, 1, lam) * inv_d,
                _horner4(tab, 2, lam) * inv_d, _horner4(tab, 3, lam) * inv_d,
                _horner4(tab, 4, lam) * inv_d, _horner4(tab, 5, lam) * inv_d,
                d * (1.0 + l4) / math.cosh(lam))
    s, c = math.sin(lam), math.cos(lam)
    em = math.exp(-lam)
    em2 = em * em
    den = 1.0 / (1.0 + em2)
    sech = (2.0 * em) * den
    th = (1.0 - em2) * den
    dl = sech - c
    idl = 1.0 / dl
    l2 = lam * lam
    return (l2 * lam * (s + c * th) * idl, l2 * s * th * idl,
            -(l2 * lam) * (s * sech + th) * idl, l2 * (1.0 - c * sech) * idl,
            lam * (s - c * th) * idl, lam * (th - s * sech) * idl,
            dl * (1.0 + 1.0 / (l2 * l2)))


@_jit
def _j0(lam, clamped):
    i = int(math.floor(lam / math.pi))
    sgn = 1 if clamped > 0 else -1
    parity = 1 if i % 2 == 0 else -1
    return i - (1 - parity * sgn) // 2


@_jit
def _evaluate(b, q, tab, below, F1, F2, A, lu):
    """(count, f) at b for the point ``q`` = (am1, am2, j1, j2, delta, k, kl, kll).

    Without ``lu``: ``det K`` as the product of the pivots of the count's elimination
    (its sign is exact with the count; for the ends of the isolating brackets).  With
    ``lu`` (the polish): ``det K`` by elimination with partial pivoting, and no count (0).
    """
    am1, am2, j1, j2, delta, k, kl, kll = q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7]
    l1, l2 = b, delta * b
    g11, g12, _, _, g22, _, cl1 = _member(l1, tab, below)
    h11, h12, h13, h14, h22, h24, cl2 = _member(l2, tab, below)
    w2 = (b * b) * (b * b)
    a, bb, cc, dd, ee, gg = k * h11, kl * h12, k * h13, kl * h14, kll * h22, kll * h24
    k11 = g11 + a - am1 * w2
    k12 = -g12 + bb
    k13, k14 = cc, dd
    k22 = g22 + ee - j1 * w2
    k23, k24 = -dd, gg
    k33 = a - am2 * w2
    k34 = -bb
    k44 = ee - j2 * w2
    f_mem = cl1 * cl2
    if lu:
        return 0, _lu_det(k11, k12, k13, k14, k22, k23, k24, k33, k34, k44, A) * f_mem
    # sign count: symmetric elimination without interchanges (continuum.sign_count)
    tiny = 2.2250738585072014e-308
    prod = 1.0
    neg = 0
    p = k11
    neg += p < 0
    prod *= p
    if p == 0:
        p = tiny
    r = 1.0 / p
    a22 = k22 - k12 * (k12 * r)
    a23 = k23 - k12 * (k13 * r)
    a24 = k24 - k12 * (k14 * r)
    a33 = k33 - k13 * (k13 * r)
    a34 = k34 - k13 * (k14 * r)
    a44 = k44 - k14 * (k14 * r)
    p = a22
    neg += p < 0
    prod *= p
    if p == 0:
        p = tiny
    r = 1.0 / p
    b33 = a33 - a23 * (a23 * r)
    b34 = a34 - a23 * (a24 * r)
    b44 = a44 - a24 * (a24 * r)
    p = b33
    neg += p < 0
    prod *= p
    if p == 0:
        p = tiny
    c44 = b44 - b34 * b34 / p
    neg += c44 < 0
    count = _j0(l1, cl1) + _j0(l2, cl2) + neg
    return count, prod * c44 * f_mem


@_jit
def _lu_det(k11, k12, k13, k14, k22, k23, k24, k33, k34, k44, A):
    """det of the symmetric 4x4 by Gaussian elimination with partial pivoting (as numpy's)."""
    A[0, 0], A[0, 1], A[0, 2], A[0, 3] = k11, k12, k13, k14
    A[1, 0], A[1, 1], A[1, 2], A[1, 3] = k12, k22, k23, k24
    A[2, 0], A[2, 1], A[2, 2], A[2, 3] = k13, k23, k33, k34
    A[3, 0], A[3, 1], A[3, 2], A[3, 3] = k14, k24, k34, k44
    det = 1.0
    for col in range(4):
        piv = col
        for r in range(col + 1, 4):
            if abs(A[r, col]) > abs(A[piv, col]):
                piv = r
        if piv != col:
            det = -det
            for j in range(col, 4):
                A[col, j], A[piv, j] = A[piv, j], A[col, j]
        d = A[col, col]
        det *= d
        if d != 0.0:
            for r in range(col + 1, 4):
                m = A[r, col] / d
                for j in range(col + 1, 4):
                    A[r, j] -= m * A[col, j]
    return det


@_jit
def _neg(v):
    return math.copysign(1.0, v) < 0.0


@_jit
def solve(Q, lower, n_modes, tab, cst, roots, status):
    """Roots of every point.  ``Q`` (npts, 8): am1, am2, j1, j2, delta, chi / aL^3,
    chi / aL^2, chi / aL; ``lower`` (npts,): Dunkerley's bound.  ``cst``: _SERIES_BELOW,
    _XATOL, _XRTOL.  Fills ``roots`` and ``status`` (:data:`STATUS`); returns the number
    of evaluations."""
    below, xatol, xrtol = cst[0], cst[1], cst[2]
    F1 = np.empty(7)
    F2 = np.empty(7)
    A = np.empty((4, 4))
    up_x = np.empty(n_modes + 1)      # lowest point counted >= j seen so far
    up_f = np.empty(n_modes + 1)
    up_n = np.zeros(n_modes + 1, dtype=np.int64)   # and its count
    ev = 0
    for i in range(Q.shape[0]):
        q = Q[i]
        st = 0
        lo = lower[i]
        n_lo, f_lo = _evaluate(lo, q, tab, below, F1, F2, A, False)
        ev += 1
        if n_lo != 0:
            status[i] = 1
            continue
        for j in range(n_modes + 1):
            up_x[j] = np.inf
            up_f[j] = 0.0
        spacing = math.pi / (1.0 + q[4])
        kk = 0
        while kk < n_modes:
            kk += 1
            # an upper end counted >= kk
            if up_x[kk] == np.inf:
                step = min(spacing, lo) if kk == 1 else spacing
                for _ in range(80):
                    x = lo + step
                    n, fx = _evaluate(x, q, tab, below, F1, F2, A, False)
                    ev += 1
                    for j in range(kk, min(n, n_modes) + 1):
                        if x < up_x[j]:
                            up_x[j], up_f[j], up_n[j] = x, fx, n
                    if n >= kk:
                        break
                    lo, f_lo = x, fx          # counted kk - 1
                    step *= 2.0
                if up_x[kk] == np.inf:
                    st = 2
                    break
            hi, f_hi, n_hi = up_x[kk], up_f[kk], up_n[kk]
            # bisect on the count until (lo, hi) holds root kk only
            for _ in range(200):
                if n_hi == kk or hi - lo <= 4 * 2.220446049250313e-16 * hi:
                    break
                mid = 0.5 * (lo + hi)
                n, fm = _evaluate(mid, q, tab, below, F1, F2, A, False)
                ev += 1
                if n >= kk:
                    for j in range(kk, min(n, n_modes) + 1):
                        if mid < up_x[j]:
                            up_x[j], up_f[j], up_n[j] = mid, fm, n
                    hi, f_hi, n_hi = mid, fm, n
                else:
                    lo, f_lo = mid, fm
            if n_hi != kk:
                # roots kk..n_hi closer than rounding (not expected): one value for all
                if hi - lo > 8 * 2.220446049250313e-16 * hi:
                    st = 3
                    break
                for j in range(kk - 1, min(n_hi, n_modes)):
                    roots[i, j] = 0.5 * (lo + hi)
                kk = n_hi
                lo, f_lo = hi, f_hi
                continue
            if _neg(f_lo) == _neg(f_hi) or f_lo == 0.0 or f_hi == 0.0:
                # not a sign change (not expected): count bisection to machine precision
                if f_lo == 0.0 or f_hi == 0.0:
                    roots[i, kk - 1] = lo if f_lo == 0.0 else hi
                    lo, f_lo = hi, f_hi         # counted kk
                    continue
                for _ in range(80):
                    mid = 0.5 * (lo + hi)
                    n, fm = _evaluate(mid, q, tab, below, F1, F2, A, False)
                    ev += 1
                    if n >= kk:
                        hi, f_hi = mid, fm
                    else:
                        lo, f_lo = mid, fm
                roots[i, kk - 1] = 0.5 * (lo + hi)
                lo, f_lo = hi, f_hi
                continue
            # Chandrupatla's method on f in (lo, hi)
            a, fa = lo, f_lo
            b, fb = hi, f_hi
            c, fc = hi, f_hi
            t = 0.5
            xm = a
            lo_new, f_lo_new = hi, f_hi     # the final bracket's upper end (counted kk)
            for _ in range(200):
                xt = a + t * (b - a)
                n, ft = _evaluate(xt, q, tab, below, F1, F2, A, True)
                ev += 1
                if _neg(ft) == _neg(fa):
                    c, fc = a, fa
                else:
                    c, fc = b, fb
                    b, fb = a, fa
                a, fa = xt, ft
                if abs(fa) < abs(fb):
                    xm, fm = a, fa
                else:
                    xm, fm = b, fb
                if a < b:
                    lo_new, f_lo_new = b, fb
                else:
                    lo_new, f_lo_new = a, fa
                if fm == 0.0:
                    break
                tol = xatol + xrtol * abs(xm)
                tlim = 0.5 * tol / abs(b - a)
                if tlim > 0.5:
                    break
                xi = (a - b) / (c - b)
                phi = (fa - fb) / (fc - fb)
                if phi * phi < xi and (1.0 - phi) * (1.0 - phi) < 1.0 - xi:
                    t = (fa / (fb - fa) * fc / (fb - fc)
                         + (c - a) / (b - a) * fa / (fc - fa) * fb / (fc - fb))
                else:
                    t = 0.5
                t = min(1.0 - tlim, max(tlim, t))
            roots[i, kk - 1] = xm
            if fm == 0.0:
                # f vanishes at xm to rounding: the side of the root is not known, the
                # isolating bracket's upper end is (counted kk)
                lo_new, f_lo_new = hi, f_hi
            lo, f_lo = lo_new, f_lo_new
        status[i] = st
    return ev
