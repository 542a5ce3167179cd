"""numba's ``njit`` as the compiled eigenvalue kernels use it (imported by them only).

``error_model="numpy"`` (a division by zero gives inf or NaN, as in the numpy solvers, not
an exception), no ``fastmath`` and no threads (reproducible bit for bit), and numba's
on-disk cache: ``__pycache__`` beside the source, or, when that is not writable, the
user's cache directory, or ``$NUMBA_CACHE_DIR`` when set.  With no writable location at
all the kernels are compiled in every process (about 13 CPU-s) instead of failing.
"""

from __future__ import annotations

import warnings

from numba import njit

__all__ = ["jit"]


_CACHE = {"on": True}


def jit(fn):
    """``njit`` with numba's on-disk cache, or without it when no location is writable
    (one warning per process, not one per function)."""
    opts = {"error_model": "numpy", "nogil": True}
    if _CACHE["on"]:
        try:
            return njit(cache=True, **opts)(fn)
        except RuntimeError as exc:  # numba: "cannot cache function ...: no locator available"
            _CACHE["on"] = False
            warnings.warn(f"flexarm: numba cannot cache the compiled eigenvalue kernels ({exc}); "
                          "they are compiled in every process (about 13 CPU-s). Set "
                          "NUMBA_CACHE_DIR to a writable directory to cache them.",
                          RuntimeWarning, stacklevel=2)
    return njit(**opts)(fn)
