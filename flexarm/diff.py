"""Cell-by-cell comparison of two snapshots, and acceptance of new results.

``flexarm diff REFERENCE_DIR NEW_DIR`` compares two directories written by
:func:`flexarm.snapshot.write_snapshot` and prints, per dataset (table or figure), the
cells that moved beyond tolerance, the cells and grid points that were added or
removed, and counts.  ``flexarm accept`` makes a new snapshot the reference.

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

Exit status
-----------
0 when every common cell is within tolerance and no dataset, variable or grid point
was added or removed; 1 when something moved, or was added or removed (a new table or
grid point is a change of the results to be accepted with ``flexarm accept``); 2 when
an input is unusable (missing directory, missing or corrupt manifest or file, hash
mismatch, bad tolerance file), with the reason on stderr.
"""

from __future__ import annotations

import argparse
import html
import json
import math
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from flexarm.snapshot import (
    MANIFEST,
    SnapshotError,
    SnapshotTable,
    read_manifest,
    read_snapshot,
)

__all__ = [
    "DEFAULT_ATOL",
    "DEFAULT_RTOL",
    "CellChange",
    "DatasetDiff",
    "DiffResult",
    "accept",
    "compare_values",
    "diff_snapshots",
    "diff_to_html_fragment",
    "format_markdown",
    "format_text",
    "load_tolerances",
    "main_accept",
    "main_diff",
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

#: Rows shown per table of the text and markdown outputs unless told otherwise.
DEFAULT_MAX_ROWS = 200

_TOL_KEYS = ("atol", "rtol")


# ------------------------------------------------------------------ tolerances


def _check_tol_pair(mapping: Any, where: str, extra: tuple[str, ...] = ()) -> None:
    if not isinstance(mapping, dict):
        raise ValueError(f"tolerances: {where} must be a mapping, got {type(mapping).__name__}")
    for key, value in mapping.items():
        if key in extra:
            continue
        if key not in _TOL_KEYS:
            allowed = ", ".join(_TOL_KEYS + extra)
            raise ValueError(f"tolerances: unknown key {where}.{key} (allowed: {allowed})")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"tolerances: {where}.{key} must be a number, got {value!r}")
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
        raise ValueError(f"tolerances must be a mapping, got {type(tolerances).__name__}")
    for key in tolerances:
        if key not in ("default", "datasets"):
            raise ValueError(f"tolerances: unknown key {key!r} (allowed: default, datasets)")
    if "default" in tolerances:
        _check_tol_pair(tolerances["default"], "default")
    datasets = tolerances.get("datasets", {}) or {}
    if not isinstance(datasets, dict):
        raise ValueError("tolerances: datasets must be a mapping of dataset names")
    for name, entry in datasets.items():
        _check_tol_pair(entry, f"datasets.{name}", extra=("variables",))
        variables = entry.get("variables", {}) or {}
        if not isinstance(variables, dict):
            raise ValueError(f"tolerances: datasets.{name}.variables must be a mapping")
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


# ------------------------------------------------------------------ comparison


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


def _text(value: Any) -> str:
    """Exact text of a cell (as in the snapshot file)."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (float, complex)):
        return repr(value)
    return str(value)


def _short(value: float | None) -> str:
    if value is None:
        return ""
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    return f"{value:+.3e}" if value else "0"


def _jsonable(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    if isinstance(value, complex):
        return repr(value)
    return value


@dataclass
class CellChange:
    """One cell that moved, or was added or removed.

    Attributes
    ----------
    dataset, variable : str
        Where the cell is.
    coords : dict
        The cell's coordinates, by dimension (in the snapshot's column order).
    status : {"moved", "added", "removed"}
    old, new : scalar or None
        Reference and new values (``None`` on the side where the cell does not exist).
    difference, tolerance : float or None
        ``new - old`` and ``atol + rtol * |old|`` for moved numeric cells.
    """

    dataset: str
    variable: str
    coords: dict[str, Any]
    status: str
    old: Any = None
    new: Any = None
    difference: float | None = None
    tolerance: float | None = None

    @property
    def coords_text(self) -> str:
        """``dim=value, ...`` (empty for a scalar)."""
        return ", ".join(f"{k}={_text(v)}" for k, v in self.coords.items())

    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable form, with display texts."""
        return {
            "dataset": self.dataset,
            "variable": self.variable,
            "coords": {k: _jsonable(v) for k, v in self.coords.items()},
            "coords_text": self.coords_text,
            "status": self.status,
            "old": _jsonable(self.old),
            "new": _jsonable(self.new),
            "old_text": _text(self.old) if self.status != "added" else "",
            "new_text": _text(self.new) if self.status != "removed" else "",
            "difference": _jsonable(self.difference),
            "difference_text": _short(self.difference),
            "tolerance": _jsonable(self.tolerance),
            "tolerance_text": f"{self.tolerance:.1e}" if self.tolerance is not None else "",
        }


@dataclass
class DatasetDiff:
    """Comparison of one dataset.

    Attributes
    ----------
    name : str
    status : {"compared", "added", "removed"}
        ``"added"``/``"removed"``: the dataset exists only in the new snapshot / only in
        the reference.
    compared, identical, within, moved, added, removed : int
        Cell counts: ``compared`` cells exist on both sides and are ``identical``,
        ``within`` tolerance or ``moved``; ``added``/``removed`` cells exist on one side.
    atol, rtol : float
        Dataset-level tolerance (variables may have their own; each moved cell carries
        the one applied).
    variables_added, variables_removed : list of str
    grid : dict
        ``{dim: {"added": [values], "removed": [values]}}`` for dimensions whose
        coordinates changed.
    moved_cells, added_cells, removed_cells : list of CellChange
    max_abs_difference : float
        Largest ``|new - old|`` over compared numeric cells (0 when none differ).
    """

    name: str
    status: str
    atol: float
    rtol: float
    compared: int = 0
    identical: int = 0
    within: int = 0
    moved: int = 0
    added: int = 0
    removed: int = 0
    max_abs_difference: float = 0.0
    variables_added: list[str] = field(default_factory=list)
    variables_removed: list[str] = field(default_factory=list)
    grid: dict[str, dict[str, list]] = field(default_factory=dict)
    moved_cells: list[CellChange] = field(default_factory=list)
    added_cells: list[CellChange] = field(default_factory=list)
    removed_cells: list[CellChange] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """No cell moved, none added or removed."""
        return self.moved == 0 and self.added == 0 and self.removed == 0

    @property
    def result(self) -> str:
        """One word for tables: unchanged, within, moved, changed, added, removed."""
        if self.status != "compared":
            return self.status
        if self.moved:
            return "moved"
        if self.added or self.removed:
            return "changed"
        return "within" if self.within else "unchanged"

    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable form."""
        return {
            "name": self.name,
            "status": self.status,
            "result": self.result,
            "ok": self.ok,
            "atol": self.atol,
            "rtol": self.rtol,
            "compared": self.compared,
            "identical": self.identical,
            "within": self.within,
            "moved": self.moved,
            "added": self.added,
            "removed": self.removed,
            "max_abs_difference": _jsonable(self.max_abs_difference),
            "variables_added": list(self.variables_added),
            "variables_removed": list(self.variables_removed),
            "grid": {
                dim: {k: [_jsonable(v) for v in vals] for k, vals in change.items()}
                for dim, change in self.grid.items()
            },
            "moved_cells": [c.to_dict() for c in self.moved_cells],
            "added_cells": [c.to_dict() for c in self.added_cells],
            "removed_cells": [c.to_dict() for c in self.removed_cells],
        }


@dataclass
class DiffResult:
    """Comparison of two snapshots; :attr:`exit_code` is the CLI's exit status.

    Attributes
    ----------
    reference, new : str
        The two directories.
    datasets : list of DatasetDiff
        Alphabetical by name, over the union of both snapshots.
    config_hash_reference, config_hash_new : str or None
    tolerance_source : str
        Where the tolerance mapping came from.
    default_atol, default_rtol : float
        Tolerance applied where no dataset or variable entry says otherwise.
    """

    reference: str
    new: str
    datasets: list[DatasetDiff]
    config_hash_reference: str | None
    config_hash_new: str | None
    tolerance_source: str
    default_atol: float
    default_rtol: float

    @property
    def ok(self) -> bool:
        """Every dataset :attr:`DatasetDiff.ok`."""
        return all(d.ok for d in self.datasets)

    @property
    def exit_code(self) -> int:
        """0 when :attr:`ok`, else 1."""
        return 0 if self.ok else 1

    def totals(self) -> dict[str, int]:
        """Cell counts summed over datasets, and dataset counts."""
        keys = ("compared", "identical", "within", "moved", "added", "removed")
        out = {k: sum(getattr(d, k) for d in self.datasets) for k in keys}
        out["datasets"] = len(self.datasets)
        out["datasets_changed"] = sum(not d.ok for d in self.datasets)
        out["datasets_added"] = sum(d.status == "added" for d in self.datasets)
        out["datasets_removed"] = sum(d.status == "removed" for d in self.datasets)
        return out

    @property
    def summary(self) -> str:
        """One line: PASS/FAIL and the counts."""
        t = self.totals()
        if self.ok:
            extra = f", {t['within']} changed within tolerance" if t["within"] else ""
            return (
                f"PASS: {t['compared']} cells in {t['datasets']} datasets within tolerance{extra}"
            )
        parts = [f"{t['moved']} moved", f"{t['added']} added", f"{t['removed']} removed"]
        return (
            f"FAIL: {', '.join(parts)} cells in {t['datasets_changed']} of {t['datasets']} datasets"
        )

    def moved_cells(self) -> list[CellChange]:
        """Moved cells of all datasets, by dataset."""
        return [c for d in self.datasets for c in d.moved_cells]

    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable form for a template (``json.dumps`` works on it)."""
        return {
            "ok": self.ok,
            "exit_code": self.exit_code,
            "summary": self.summary,
            "reference": self.reference,
            "new": self.new,
            "config_hash": {"reference": self.config_hash_reference, "new": self.config_hash_new},
            "tolerance_source": self.tolerance_source,
            "default_tolerance": {"atol": self.default_atol, "rtol": self.default_rtol},
            "totals": self.totals(),
            "datasets": [d.to_dict() for d in self.datasets],
            "moved_cells": [c.to_dict() for c in self.moved_cells()],
            "added_cells": [c.to_dict() for d in self.datasets for c in d.added_cells],
            "removed_cells": [c.to_dict() for d in self.datasets for c in d.removed_cells],
        }


def _coord_key(value: Any) -> tuple:
    """Hashable key of a coordinate value; numbers compare by value, NaN equals NaN."""
    if isinstance(value, bool):
        return ("b", value)
    if isinstance(value, (int, float)):
        value = float(value)
        return ("n", "nan") if math.isnan(value) else ("n", value)
    if isinstance(value, complex):
        return ("c", repr(value))
    return ("s", str(value))


class _KeyCache(dict):
    """Memoised :func:`_coord_key`, keyed by type too (so ``1`` and ``True`` differ)."""

    def __missing__(self, typed):
        key = self[typed] = _coord_key(typed[1])
        return key

    def of(self, value: Any) -> tuple:
        return self[(type(value), value)]


def _cells(table: SnapshotTable, keys: _KeyCache) -> dict[tuple, tuple[dict, Any]]:
    """``{(variable, coord keys): (coords, value)}`` in file order."""
    dims = table.dim_names
    positions = {
        var: [(i, d) for i, d in enumerate(dims) if d in meta["dims"]]
        for var, meta in table.variables.items()
    }
    cells = {}
    for row in table.rows:
        variable = row[-2]
        pos = positions[variable]
        key = (variable, tuple([(d, keys.of(row[i])) for i, d in pos]))
        cells[key] = (pos, row)
    return cells


def _coords(cell: tuple) -> dict[str, Any]:
    pos, row = cell
    return {d: row[i] for i, d in pos}


def _grid_values(table: SnapshotTable, keys: _KeyCache) -> dict[str, dict[tuple, Any]]:
    dims = table.dim_names
    values: dict[str, dict[tuple, Any]] = {d: {} for d in dims}
    for i, d in enumerate(dims):
        seen = values[d]
        for row in table.rows:
            if row[i] is not None:
                seen.setdefault(keys.of(row[i]), row[i])
    return values


def _diff_tables(
    name: str,
    ref: SnapshotTable | None,
    new: SnapshotTable | None,
    tolerances: dict,
    atol: float | None,
    rtol: float | None,
) -> DatasetDiff:
    d_atol, d_rtol = resolve_tolerance(tolerances, name, atol=atol, rtol=rtol)
    status = (
        "compared"
        if ref is not None and new is not None
        else ("added" if ref is None else "removed")
    )
    out = DatasetDiff(name=name, status=status, atol=d_atol, rtol=d_rtol)
    keys = _KeyCache()
    ref_cells = _cells(ref, keys) if ref is not None else {}
    new_cells = _cells(new, keys) if new is not None else {}

    if ref is not None and new is not None:
        out.variables_added = sorted(set(new.variables) - set(ref.variables))
        out.variables_removed = sorted(set(ref.variables) - set(new.variables))
        ref_grid, new_grid = _grid_values(ref, keys), _grid_values(new, keys)
        for dim in sorted(set(ref_grid) | set(new_grid)):
            r, n = ref_grid.get(dim, {}), new_grid.get(dim, {})
            added = [v for k, v in n.items() if k not in r]
            removed = [v for k, v in r.items() if k not in n]
            if added or removed:
                out.grid[dim] = {"added": added, "removed": removed}

    tol_cache: dict[str, tuple[float, float]] = {}
    counts = {"identical": 0, "within": 0, "moved": 0}
    for key, cell in new_cells.items():
        variable, new_value = key[0], cell[1][-1]
        ref_cell = ref_cells.get(key)
        if ref_cell is None:
            out.added_cells.append(
                CellChange(name, variable, _coords(cell), "added", new=new_value)
            )
            continue
        if variable not in tol_cache:
            tol_cache[variable] = resolve_tolerance(
                tolerances, name, variable, atol=atol, rtol=rtol
            )
        old_value = ref_cell[1][-1]
        if (
            old_value == new_value
            and type(old_value) is type(new_value)
            and (not isinstance(old_value, float) or old_value != 0.0)
        ):
            counts["identical"] += 1  # fast path; signed zeros go through compare_values
            continue
        verdict, difference, tolerance = compare_values(old_value, new_value, *tol_cache[variable])
        counts[verdict] += 1
        if difference is not None and not math.isnan(difference):
            out.max_abs_difference = max(out.max_abs_difference, abs(difference))
        if verdict == "moved":
            out.moved_cells.append(
                CellChange(
                    name,
                    variable,
                    _coords(cell),
                    "moved",
                    old_value,
                    new_value,
                    difference,
                    tolerance,
                )
            )
    out.identical, out.within, out.moved = counts["identical"], counts["within"], counts["moved"]
    out.compared = sum(counts.values())
    for key, cell in ref_cells.items():
        if key not in new_cells:
            out.removed_cells.append(
                CellChange(name, key[0], _coords(cell), "removed", old=cell[1][-1])
            )
    out.added, out.removed = len(out.added_cells), len(out.removed_cells)
    return out


def diff_snapshots(
    ref_dir: str | os.PathLike,
    new_dir: str | os.PathLike,
    *,
    atol: float | None = None,
    rtol: float | None = None,
    tolerances: dict | None = None,
) -> DiffResult:
    """Compare two snapshots cell by cell.

    Parameters
    ----------
    ref_dir, new_dir : path
        The reference (accepted) snapshot and the new one.
    atol, rtol : float, optional
        Override every tolerance (the ``--atol`` / ``--rtol`` flags).
    tolerances : dict, optional
        Tolerance mapping; by default the one recorded in the new snapshot's manifest,
        else the reference's (see the module docstring).

    Returns
    -------
    DiffResult

    Raises
    ------
    SnapshotError
        When either snapshot is unusable (the CLI's exit status 2).
    ValueError
        When ``atol``/``rtol`` are negative or the tolerance mapping is invalid.
    """
    for label, value in (("atol", atol), ("rtol", rtol)):
        if value is not None and (not math.isfinite(value) or value < 0):
            raise ValueError(f"{label} must be finite and >= 0, got {value!r}")
    ref_manifest, new_manifest = read_manifest(ref_dir), read_manifest(new_dir)
    ref_tables, new_tables = read_snapshot(ref_dir), read_snapshot(new_dir)

    if tolerances is not None:
        source = "given"
    elif new_manifest.get("tolerances"):
        tolerances, source = new_manifest["tolerances"], f"{Path(new_dir) / MANIFEST}"
    elif ref_manifest.get("tolerances"):
        tolerances, source = ref_manifest["tolerances"], f"{Path(ref_dir) / MANIFEST}"
    else:
        source = "built-in defaults"
    try:
        tolerances = validate_tolerances(tolerances)
    except ValueError as err:
        raise SnapshotError(f"{source}: {err}") from err
    if atol is not None or rtol is not None:
        source += " (overridden on the command line)"
    default_atol, default_rtol = resolve_tolerance(tolerances, "", atol=atol, rtol=rtol)

    names = sorted(set(ref_tables) | set(new_tables))
    datasets = [
        _diff_tables(name, ref_tables.get(name), new_tables.get(name), tolerances, atol, rtol)
        for name in names
    ]
    return DiffResult(
        reference=str(ref_dir),
        new=str(new_dir),
        datasets=datasets,
        config_hash_reference=ref_manifest.get("config_hash"),
        config_hash_new=new_manifest.get("config_hash"),
        tolerance_source=source,
        default_atol=default_atol,
        default_rtol=default_rtol,
    )


# ------------------------------------------------------------------ rendering


def _fmt_values(values: list) -> str:
    return ", ".join(_text(v) for v in values) or "none"


def _header_lines(result: DiffResult) -> list[str]:
    lines = [
        f"Reference: {result.reference}  (config_hash {result.config_hash_reference})",
        f"New:       {result.new}  (config_hash {result.config_hash_new})",
        (
            "Tolerance: |new - old| <= atol + rtol*|old|, default atol="
            f"{result.default_atol:g}, rtol={result.default_rtol:g};"
            f" from {result.tolerance_source}"
        ),
    ]
    if result.config_hash_reference != result.config_hash_new:
        lines.append("Note: the two snapshots were made with different configurations.")
    return lines


_COUNT_COLUMNS = ("compared", "moved", "within", "added", "removed")


def _capped(rows: list, max_rows: int | None) -> tuple[list, int]:
    if max_rows is None or max_rows <= 0 or len(rows) <= max_rows:
        return rows, 0
    return rows[:max_rows], len(rows) - max_rows


def format_text(result: DiffResult, *, max_rows: int | None = DEFAULT_MAX_ROWS) -> str:
    """Plain-text report for a terminal or CI log.

    Parameters
    ----------
    result : DiffResult
    max_rows : int or None
        Cells listed per dataset and kind (moved, added, removed); ``None`` or 0 lists
        all, the rest is counted on a ``... N more`` line.
    """
    lines = _header_lines(result) + [""]
    table = [("dataset", "result") + _COUNT_COLUMNS]
    for d in result.datasets:
        table.append(
            (d.name, d.result.upper() if not d.ok else d.result)
            + tuple(str(getattr(d, k)) for k in _COUNT_COLUMNS)
        )
    widths = [max(len(row[i]) for row in table) for i in range(len(table[0]))]
    for j, row in enumerate(table):
        cells = [
            row[i].ljust(widths[i]) if i < 2 else row[i].rjust(widths[i]) for i in range(len(row))
        ]
        lines.append("  ".join(cells).rstrip())
        if j == 0:
            lines.append("  ".join("-" * w for w in widths))

    for d in result.datasets:
        if d.ok:
            continue
        lines.append("")
        if d.status == "added":
            lines.append(f"{d.name}: ADDED dataset (only in the new snapshot), {d.added} cells")
        elif d.status == "removed":
            lines.append(f"{d.name}: REMOVED dataset (only in the reference), {d.removed} cells")
        else:
            lines.append(
                f"{d.name}: {d.moved} moved, {d.added} added, {d.removed} removed"
                f" of {d.compared} compared cells"
            )
        for var in d.variables_added:
            lines.append(f"  variable added: {var}")
        for var in d.variables_removed:
            lines.append(f"  variable removed: {var}")
        for dim, change in d.grid.items():
            lines.append(
                f"  grid {dim}: added {_fmt_values(change['added'])};"
                f" removed {_fmt_values(change['removed'])}"
            )
        shown, more = _capped(d.moved_cells, max_rows)
        for c in shown:
            lines.append(
                f"  MOVED   {c.variable} [{c.coords_text}]: {_text(c.old)} -> {_text(c.new)}"
                f"  (diff {_short(c.difference)}"
                + (f", tol {c.tolerance:.1e})" if c.tolerance is not None else ")")
            )
        if more:
            lines.append(f"  ... {more} more moved cells")
        if d.status == "compared":
            for kind, cells, attr in (
                ("ADDED  ", d.added_cells, "new"),
                ("REMOVED", d.removed_cells, "old"),
            ):
                shown, more = _capped(cells, max_rows)
                for c in shown:
                    lines.append(
                        f"  {kind} {c.variable} [{c.coords_text}] = {_text(getattr(c, attr))}"
                    )
                if more:
                    lines.append(f"  ... {more} more {kind.strip().lower()} cells")
    lines += ["", result.summary]
    return "\n".join(lines) + "\n"


def _md(text: Any) -> str:
    return str(text).replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


def format_markdown(result: DiffResult, *, max_rows: int | None = DEFAULT_MAX_ROWS) -> str:
    """Markdown report for pull requests and CI summaries.

    A table of counts per dataset, then the moved cells as a table, then grid changes
    and added/removed datasets, variables and cells.  Each cell table lists at most
    ``max_rows`` rows, followed by a ``... N more`` line.
    """
    status = "PASS" if result.ok else "FAIL"
    lines = [f"### Snapshot diff: {status}", ""]
    lines += [f"- {_md(line)}" for line in _header_lines(result)]
    lines += [f"- **{_md(result.summary)}**", ""]
    lines.append("| dataset | result | " + " | ".join(_COUNT_COLUMNS) + " |")
    lines.append("|---|---|" + "---:|" * len(_COUNT_COLUMNS))
    for d in result.datasets:
        label = f"**{d.result}**" if not d.ok else d.result
        lines.append(
            f"| `{_md(d.name)}` | {label} | "
            + " | ".join(str(getattr(d, k)) for k in _COUNT_COLUMNS)
            + " |"
        )

    moved = result.moved_cells()
    if moved:
        lines += ["", "#### Moved cells", ""]
        lines.append("| dataset | variable | coordinates | old | new | difference | tolerance |")
        lines.append("|---|---|---|---:|---:|---:|---:|")
        shown, more = _capped(moved, max_rows)
        for c in shown:
            tol = f"{c.tolerance:.1e}" if c.tolerance is not None else ""
            lines.append(
                f"| `{_md(c.dataset)}` | `{_md(c.variable)}` | {_md(c.coords_text)} | "
                f"{_md(_text(c.old))} | {_md(_text(c.new))} | {_short(c.difference)} | {tol} |"
            )
        if more:
            lines += ["", f"... {more} more moved cells"]

    structural = []
    for d in result.datasets:
        if d.status == "added":
            structural.append(f"- `{_md(d.name)}`: dataset **added** ({d.added} cells)")
        elif d.status == "removed":
            structural.append(f"- `{_md(d.name)}`: dataset **removed** ({d.removed} cells)")
        for var in d.variables_added:
            structural.append(f"- `{_md(d.name)}`: variable `{_md(var)}` added")
        for var in d.variables_removed:
            structural.append(f"- `{_md(d.name)}`: variable `{_md(var)}` removed")
        for dim, change in d.grid.items():
            structural.append(
                f"- `{_md(d.name)}`, grid `{_md(dim)}`: added {_md(_fmt_values(change['added']))};"
                f" removed {_md(_fmt_values(change['removed']))}"
            )
    if structural:
        lines += ["", "#### Added and removed", ""] + structural

    cells = [
        c
        for d in result.datasets
        if d.status == "compared"
        for c in d.added_cells + d.removed_cells
    ]
    if cells:
        lines += ["", "#### Added and removed cells", ""]
        lines.append("| dataset | change | variable | coordinates | value |")
        lines.append("|---|---|---|---|---:|")
        shown, more = _capped(cells, max_rows)
        for c in shown:
            value = c.new if c.status == "added" else c.old
            lines.append(
                f"| `{_md(c.dataset)}` | {c.status} | `{_md(c.variable)}` | "
                f"{_md(c.coords_text)} | {_md(_text(value))} |"
            )
        if more:
            lines += ["", f"... {more} more added or removed cells"]
    return "\n".join(lines) + "\n"


def diff_to_html_fragment(result: DiffResult, *, max_rows: int | None = DEFAULT_MAX_ROWS) -> str:
    """HTML fragment for the report's "Changes against the reference" page.

    A summary paragraph (class ``diff-pass`` or ``diff-fail``), a table of counts
    (class ``diff-counts``) and, when cells moved, a table of them (class
    ``diff-moved``).  Everything is escaped.  A template that wants its own markup can
    use ``result.to_dict()`` instead.
    """
    e = html.escape
    css = "diff-pass" if result.ok else "diff-fail"
    parts = [
        f'<p class="diff-summary {css}">{e(result.summary)}</p>',
        '<table class="diff-counts">',
        "<thead><tr><th>dataset</th><th>result</th>"
        + "".join(f"<th>{k}</th>" for k in _COUNT_COLUMNS)
        + "</tr></thead><tbody>",
    ]
    for d in result.datasets:
        parts.append(
            f'<tr class="{"ok" if d.ok else "changed"}"><td>{e(d.name)}</td><td>{e(d.result)}</td>'
            + "".join(f'<td class="num">{getattr(d, k)}</td>' for k in _COUNT_COLUMNS)
            + "</tr>"
        )
    parts.append("</tbody></table>")
    moved = result.moved_cells()
    if moved:
        parts.append(
            '<table class="diff-moved"><thead><tr><th>dataset</th><th>variable</th>'
            "<th>coordinates</th><th>old</th><th>new</th><th>difference</th>"
            "<th>tolerance</th></tr></thead><tbody>"
        )
        shown, more = _capped(moved, max_rows)
        for c in shown:
            d = c.to_dict()
            parts.append(
                f"<tr><td>{e(c.dataset)}</td><td>{e(c.variable)}</td><td>{e(c.coords_text)}</td>"
                f'<td class="num">{e(d["old_text"])}</td><td class="num">{e(d["new_text"])}</td>'
                f'<td class="num">{e(d["difference_text"])}</td>'
                f'<td class="num">{e(d["tolerance_text"])}</td></tr>'
            )
        parts.append("</tbody></table>")
        if more:
            parts.append(f"<p>... {more} more moved cells</p>")
    return "\n".join(parts) + "\n"


# ------------------------------------------------------------------ accept


def accept(new_dir: str | os.PathLike, reference_dir: str | os.PathLike) -> Path:
    """Make the snapshot in ``new_dir`` the reference.

    The manifest and the files it lists are copied (nothing else) into a temporary
    sibling of ``reference_dir``, checked, and renamed into place; the previous
    reference, if any, is moved aside first and deleted afterwards (restored if the
    final rename fails).  Files of the previous reference directory that are not part
    of the new snapshot are therefore removed.

    Parameters
    ----------
    new_dir : path
        A snapshot written by :func:`flexarm.snapshot.write_snapshot`.
    reference_dir : path
        Where the accepted snapshot lives (``report/reference``).

    Returns
    -------
    pathlib.Path
        ``reference_dir``.

    Raises
    ------
    SnapshotError
        When ``new_dir`` is not a usable snapshot, or the two paths overlap.
    """
    new_dir, reference_dir = Path(new_dir), Path(reference_dir)
    manifest = read_manifest(new_dir)
    read_snapshot(new_dir)  # checks every file against its hash
    new_abs, ref_abs = new_dir.resolve(), reference_dir.resolve()
    if new_abs == ref_abs or ref_abs in new_abs.parents or new_abs in ref_abs.parents:
        raise SnapshotError(f"cannot accept {new_dir} into {reference_dir}: the paths overlap")
    parent = ref_abs.parent
    parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=parent, prefix=f".{ref_abs.name}.new-"))
    try:
        for name in [MANIFEST] + sorted(e["file"] for e in manifest["datasets"].values()):
            shutil.copyfile(new_dir / name, tmp / name)
        os.chmod(tmp, 0o755)
        read_snapshot(tmp)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = None
    if ref_abs.exists() or ref_abs.is_symlink():
        old = Path(tempfile.mkdtemp(dir=parent, prefix=f".{ref_abs.name}.old-"))
        os.rmdir(old)
        os.rename(ref_abs, old)
    try:
        os.rename(tmp, ref_abs)
    except BaseException:
        if old is not None:
            os.rename(old, ref_abs)
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    return reference_dir


# ------------------------------------------------------------------ CLI


def _parse(parser: argparse.ArgumentParser, argv: list[str] | None) -> argparse.Namespace | int:
    try:
        return parser.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a usage error (2)
        return exc.code if isinstance(exc.code, int) else 2


def _nonneg_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"must be finite and >= 0: {text!r}")
    return value


def _diff_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="flexarm diff",
        description="Compare two result snapshots cell by cell. Exit status: 0 all within"
        " tolerance, 1 something moved or was added/removed, 2 unusable input.",
        epilog="Tolerance: |new - old| <= atol + rtol*|old|. By default per dataset/variable"
        " from the new snapshot's manifest (the run's config), else the reference's, else"
        f" atol={DEFAULT_ATOL:g}, rtol={DEFAULT_RTOL:g}. Accept new results with"
        " 'flexarm accept'.",
    )
    parser.add_argument(
        "reference", metavar="REFERENCE_DIR", help="accepted snapshot (report/reference)"
    )
    parser.add_argument("new", metavar="NEW_DIR", help="new snapshot (results/snapshot)")
    parser.add_argument(
        "--atol",
        type=_nonneg_float,
        help="absolute tolerance for every cell (overrides all others)",
    )
    parser.add_argument(
        "--rtol",
        type=_nonneg_float,
        help="relative tolerance for every cell (overrides all others)",
    )
    parser.add_argument(
        "--tolerances",
        metavar="FILE",
        help="YAML tolerance mapping (default, datasets.NAME[.variables.VAR]); a config file with a 'tolerances:' key works too",
    )
    parser.add_argument(
        "--format",
        choices=("text", "markdown"),
        default="text",
        help="output format (default: text)",
    )
    parser.add_argument(
        "--max-rows",
        type=int,
        default=DEFAULT_MAX_ROWS,
        metavar="N",
        help=f"cells listed per table before '... N more' (default {DEFAULT_MAX_ROWS}; 0 lists all)",
    )
    parser.add_argument(
        "--json", metavar="FILE", help="also write the full result as JSON (for the report page)"
    )
    return parser


def main_diff(argv: list[str] | None = None) -> int:
    """``flexarm diff``: compare two snapshots; returns the exit status."""
    args = _parse(_diff_parser(), argv)
    if isinstance(args, int):
        return args
    try:
        tolerances = load_tolerances(args.tolerances) if args.tolerances else None
        result = diff_snapshots(
            args.reference, args.new, atol=args.atol, rtol=args.rtol, tolerances=tolerances
        )
    except (SnapshotError, ValueError) as err:
        print(f"flexarm diff: error: {err}", file=sys.stderr)
        return 2
    render = format_markdown if args.format == "markdown" else format_text
    sys.stdout.write(render(result, max_rows=args.max_rows))
    if args.json:
        path = Path(args.json)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(
            json.dumps(result.to_dict(), indent=2, sort_keys=True) + "\n", encoding="utf-8"
        )
    return result.exit_code


def _accept_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="flexarm accept",
        description="Make a new snapshot the accepted reference: replaces the reference"
        " directory with a copy of the snapshot, so the change is reviewed in the commit's diff.",
        epilog="Then: git diff -- report/reference; git add report/reference; git commit",
    )
    parser.add_argument(
        "--from",
        dest="source",
        default="results/snapshot",
        metavar="DIR",
        help="new snapshot (default: results/snapshot)",
    )
    parser.add_argument(
        "--to",
        dest="target",
        default="report/reference",
        metavar="DIR",
        help="reference to replace (default: report/reference)",
    )
    return parser


def main_accept(argv: list[str] | None = None) -> int:
    """``flexarm accept``: replace the reference with a new snapshot; returns the exit status."""
    args = _parse(_accept_parser(), argv)
    if isinstance(args, int):
        return args
    summary = None
    try:
        if Path(args.target, MANIFEST).is_file():
            try:
                summary = diff_snapshots(args.target, args.source).summary
            except SnapshotError:
                summary = None  # the old reference is being replaced anyway
        accept(args.source, args.target)
    except (SnapshotError, OSError) as err:
        print(f"flexarm accept: error: {err}", file=sys.stderr)
        return 2
    n = len(read_manifest(args.target)["datasets"])
    print(f"Accepted {n} datasets from {args.source} into {args.target}.")
    if summary:
        print(f"Against the previous reference: {summary}")
    print(f"Review and commit: git diff -- {args.target}")
    return 0
