"""Tolerances of a snapshot diff: the mapping, its checks, and the test of one cell.

A bad tolerance mapping raises :class:`ValueError` whatever is wrong with it (a value of
the wrong type too): it is a bad configuration value, reported as such.

Tolerance
---------
A numeric cell is *within tolerance* when

    |new - old| <= atol + rtol * |old|

(``numpy.isclose`` with the reference as the scale).  NaN equals NaN; NaN against a
number, and an infinity against anything but the same infinity, have moved.  Text cells
(labels) must be equal.  A cell's ``atol`` and ``rtol`` are looked up, each on its own,
in this order:

1. ``--atol`` / ``--rtol`` on the command line (``atol=`` / ``rtol=`` arguments);
2. the tolerance mapping: ``--tolerances FILE`` (``tolerances=``) if given, else the one
   recorded in the *new* snapshot's manifest (that is, the configuration of the run
   being checked), else the one in the reference's manifest; inside it, the variable's
   entry, then the dataset's entry, then ``default``;
3. :data:`DEFAULT_ATOL` and :data:`DEFAULT_RTOL`, both ``1e-9``.

The tolerance mapping (YAML or the manifest's JSON; a top-level ``tolerances:`` key is
unwrapped so the workflow's config file can be passed as it is)::

    default: {atol: 1.0e-9, rtol: 1.0e-9}
    datasets:
      table3:
        rtol: 1.0e-6
        variables:
          beta_2: {atol: 1.0e-12}
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import yaml

__all__ = [
    "DEFAULT_ATOL",
    "DEFAULT_RTOL",
    "compare_values",
    "load_tolerances",
    "resolve_tolerance",
    "validate_tolerances",
]

#: Absolute tolerance used when neither the command line nor a tolerance mapping sets
#: one.  The reported numbers are nondimensional and O(1e-3 .. 1e3); the solver polishes
#: roots to near machine precision, so 1e-9 leaves ~6 orders of margin for platform and
#: library round-off while catching any change of the model or of a solver setting.
DEFAULT_ATOL = 1e-9
#: Relative tolerance used when nothing else sets one (see :data:`DEFAULT_ATOL`).
DEFAULT_RTOL = 1e-9


_TOL_KEYS = ("atol", "rtol")


# ------------------------------------------------------------------ tolerances


def _check_tol_pair(mapping: Any, where: str, extra: tuple[str, ...] = ()) -> None:
    if not isinstance(mapping, dict):
        kind = type(mapping).__name__
        raise ValueError(f"tolerances: {where} must be a mapping, got {kind}")  # noqa: TRY004 - a bad value
    for key, value in mapping.items():
        if key in extra:
            continue
        if key not in _TOL_KEYS:
            allowed = ", ".join(_TOL_KEYS + extra)
            raise ValueError(f"tolerances: unknown key {where}.{key} (allowed: {allowed})")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"tolerances: {where}.{key} must be a number, got {value!r}")  # noqa: TRY004 - a bad value
        if not math.isfinite(value) or value < 0:
            raise ValueError(f"tolerances: {where}.{key} must be finite and >= 0, got {value!r}")


def validate_tolerances(tolerances: Any) -> dict:
    """Check a tolerance mapping and return it (unwrapping a ``tolerances:`` key).

    Parameters
    ----------
    tolerances : dict or None
        ``{"default": {...}, "datasets": {name: {"atol", "rtol", "variables": {...}}}}``;
        every level optional.  ``None`` gives an empty mapping.

    Raises
    ------
    ValueError
        Naming the offending key, for unknown keys and for values that are not finite
        non-negative numbers.
    """
    if tolerances is None:
        return {}
    if isinstance(tolerances, dict) and set(tolerances) == {"tolerances"}:
        tolerances = tolerances["tolerances"] or {}
    elif isinstance(tolerances, dict) and "tolerances" in tolerances:
        # A whole workflow config: take its tolerances section.
        tolerances = tolerances["tolerances"] or {}
    if not isinstance(tolerances, dict):
        kind = type(tolerances).__name__
        raise ValueError(f"tolerances must be a mapping, got {kind}")  # noqa: TRY004 - a bad value
    for key in tolerances:
        if key not in ("default", "datasets"):
            raise ValueError(f"tolerances: unknown key {key!r} (allowed: default, datasets)")
    if "default" in tolerances:
        _check_tol_pair(tolerances["default"], "default")
    datasets = tolerances.get("datasets", {}) or {}
    if not isinstance(datasets, dict):
        raise ValueError("tolerances: datasets must be a mapping of dataset names")  # noqa: TRY004 - a bad value
    for name, entry in datasets.items():
        _check_tol_pair(entry, f"datasets.{name}", extra=("variables",))
        variables = entry.get("variables", {}) or {}
        if not isinstance(variables, dict):
            raise ValueError(f"tolerances: datasets.{name}.variables must be a mapping")  # noqa: TRY004 - a bad value
        for var, pair in variables.items():
            _check_tol_pair(pair, f"datasets.{name}.variables.{var}")
    return tolerances


def load_tolerances(path: str | os.PathLike) -> dict:
    """Read a tolerance mapping from a YAML (or JSON) file.

    Raises
    ------
    SnapshotError
        When the file is missing, is not YAML, or its mapping is invalid; the message
        names the file and the key.
    """
    # imported here: the workflow's config check reads tolerances without loading xarray
    from flexarm.regression.snapshot import SnapshotError

    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as err:
        raise SnapshotError(f"{path}: cannot read tolerance file: {err.strerror}") from err
    except yaml.YAMLError as err:
        raise SnapshotError(f"{path}: tolerance file is not valid YAML: {err}") from err
    try:
        return validate_tolerances(data)
    except ValueError as err:
        raise SnapshotError(f"{path}: {err}") from err


def resolve_tolerance(
    tolerances: dict | None,
    dataset: str,
    variable: str | None = None,
    *,
    atol: float | None = None,
    rtol: float | None = None,
) -> tuple[float, float]:
    """``(atol, rtol)`` for one variable of one dataset (see the module docstring).

    Parameters
    ----------
    tolerances : dict or None
        A validated tolerance mapping.
    dataset, variable : str
        Where the cell is; ``variable=None`` gives the dataset-level tolerance.
    atol, rtol : float, optional
        Overrides (the command-line flags).
    """
    tolerances = tolerances or {}
    entry = (tolerances.get("datasets") or {}).get(dataset) or {}
    levels = [
        {"atol": atol, "rtol": rtol},
        ((entry.get("variables") or {}).get(variable) or {}) if variable else {},
        entry,
        tolerances.get("default") or {},
        {"atol": DEFAULT_ATOL, "rtol": DEFAULT_RTOL},
    ]
    resolved = []
    for key in _TOL_KEYS:
        resolved.append(float(next(lv[key] for lv in levels if lv.get(key) is not None)))
    return resolved[0], resolved[1]


# ------------------------------------------------------------------ one cell


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float, complex)) and not isinstance(value, str)


def compare_values(
    old: Any, new: Any, atol: float, rtol: float
) -> tuple[str, float | None, float | None]:
    """Compare two cells.

    Returns
    -------
    status : {"identical", "within", "moved"}
        ``"within"`` when the cells differ but by no more than the tolerance.
    difference : float or None
        ``new - old`` (its modulus for complex cells); NaN when one side is NaN;
        ``None`` for text.
    tolerance : float or None
        ``atol + rtol * |old|`` for numbers, ``None`` for text.
    """
    if _is_number(old) and _is_number(new):
        if isinstance(old, complex) or isinstance(new, complex):
            old_c, new_c = complex(old), complex(new)
            if old_c == new_c or (_cnan(old_c) and _cnan(new_c)):
                return "identical", 0.0, atol + rtol * abs(old_c) if not _cnan(old_c) else atol
            tol = atol + rtol * abs(old_c)
            diff = abs(new_c - old_c)
            if _cnan(old_c) or _cnan(new_c) or not math.isfinite(diff):
                return "moved", math.nan, tol
            return ("within" if diff <= tol else "moved"), diff, tol
        old_f, new_f = float(old), float(new)
        old_nan, new_nan = math.isnan(old_f), math.isnan(new_f)
        if old_nan and new_nan:
            return "identical", 0.0, atol
        tol = atol + rtol * abs(old_f) if not old_nan else atol
        if old_nan or new_nan:
            return "moved", math.nan, tol
        if old_f == new_f and math.copysign(1, old_f) == math.copysign(1, new_f):
            return "identical", 0.0, tol
        if math.isinf(old_f) or math.isinf(new_f):
            return ("within" if old_f == new_f else "moved"), new_f - old_f, tol
        diff = new_f - old_f
        return ("within" if abs(diff) <= tol else "moved"), diff, tol
    if type(old) is type(new) and old == new:
        return "identical", None, None
    return "moved", None, None


def _cnan(z: complex) -> bool:
    return math.isnan(z.real) or math.isnan(z.imag)
