"""Sampling helpers shared by the solver tests."""

import numpy as np

from flexarm.physics import modal


def log_uniform_points(n, seed, domain, names=modal.PARAMETERS, zero_fraction=0.2):
    """n points log-uniform over the box ``domain`` (a mass range starting at 0 is drawn
    log-uniform from 1e-3 and set to 0 in ``zero_fraction`` of the points)."""
    rng = np.random.default_rng(seed)
    out = {}
    for k in names:
        lo, hi = domain[k]
        a = np.log10(lo) if lo > 0 else -3.0
        v = 10.0 ** rng.uniform(a, np.log10(hi), n)
        if lo == 0:
            v[rng.random(n) < zero_fraction] = 0.0
        out[k] = v
    return out
