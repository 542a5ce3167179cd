"""The text, markdown and HTML forms of a snapshot diff (:mod:`flexarm.regression.diff`).

Text for a terminal or CI log, markdown for pull requests and CI summaries, an HTML
fragment for the report's "Changes against the reference" page.
"""

from __future__ import annotations

import html
from typing import Any

from flexarm.regression.diff import DiffResult, cell_text, difference_text

__all__ = [
    "DEFAULT_MAX_ROWS",
    "diff_to_html_fragment",
    "format_markdown",
    "format_text",
]

#: Rows shown per table of the text and markdown outputs unless told otherwise.
DEFAULT_MAX_ROWS = 200


def _fmt_values(info: dict) -> str:
    """``3 (0.5, 1.5, 2.5)`` or ``1,000 (0 ... 20; first: 0, 0.02, ...)``."""
    n = info["count"]
    if not n:
        return "none"
    values = ", ".join(cell_text(v) for v in info["values"])
    if n <= len(info["values"]):
        return f"{n:,} ({values})"
    span = f"{cell_text(info['range'][0])} ... {cell_text(info['range'][1])}; " \
        if "range" in info else ""
    return f"{n:,} ({span}first: {values}, ...)"


def _change_lines(d) -> list[str]:
    """What was added or removed in one dataset, one line each (bounded)."""
    lines = []
    if d.status == "added":
        lines.append(f"dataset added (only in the new snapshot), {d.added:,} cells")
    elif d.status == "removed":
        lines.append(f"dataset removed (only in the reference), {d.removed:,} cells")
    lines += [f"variable added: {var}" for var in d.variables_added]
    lines += [f"variable removed: {var}" for var in d.variables_removed]
    for dim, change in d.grid.items():
        lines.append(f"{dim}: values added {_fmt_values(change['added'])}; "
                     f"removed {_fmt_values(change['removed'])}")
    for var, dims in d.dims_changed.items():
        lines.append(f"variable {var}: dimensions {', '.join(dims['reference'])} -> "
                     f"{', '.join(dims['new'])} (its cells count as removed and added)")
    return lines


def _where_max(d) -> str:
    if not d.where_max:
        return ""
    where = ", ".join(f"{k}={cell_text(v)}" for k, v in d.where_max.items() if k != "variable")
    return f"max |difference| {d.max_abs_difference:.3e} at {d.where_max['variable']} [{where}]"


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
    lines += [f"Note: {note}" for note in result.notes]
    return lines


_COUNT_COLUMNS = ("compared", "moved", "within", "added", "removed")


def _counts(d) -> tuple[str, ...]:
    return tuple(f"{getattr(d, k):,}" for k in _COUNT_COLUMNS)


def _text_table(header: tuple[str, ...], rows: list[tuple[str, ...]], *, left: int) -> list[str]:
    """Lines of a plain-text table: columns two spaces apart, each as wide as its widest
    cell, the first ``left`` columns left-aligned and the others right-aligned, a dashed
    rule under the header, no trailing blanks."""
    table = [header, *rows]
    widths = [max(len(row[i]) for row in table) for i in range(len(header))]
    lines = []
    for j, row in enumerate(table):
        cells = [c.ljust(w) if i < left else c.rjust(w)
                 for i, (c, w) in enumerate(zip(row, widths, strict=True))]
        lines.append("  ".join(cells).rstrip())
        if j == 0:
            lines.append("  ".join("-" * w for w in widths))
    return lines


def _markdown_table(header: tuple[str, ...], align: str, rows: list[tuple[str, ...]]) -> list[str]:
    """Lines of a markdown table; ``align`` has one letter per column, ``l`` or ``r``.

    Cells are written as given (escape them with :func:`_md`), unpadded.
    """
    rule = "|" + "".join("---:|" if a == "r" else "---|" for a in align)
    return ["| " + " | ".join(header) + " |", rule] + ["| " + " | ".join(r) + " |" for r in rows]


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
    lines += _text_table(
        ("dataset", "result") + _COUNT_COLUMNS,
        [(d.name, d.result.upper() if not d.ok else d.result) + _counts(d)
         for d in result.datasets],
        left=2,
    )

    for d in result.datasets:
        changes, where = _change_lines(d), _where_max(d)
        if not (d.moved or changes):
            continue
        lines.append("")
        lines.append(f"{d.name}: {d.moved:,} moved, {d.added:,} added, {d.removed:,} removed "
                     f"of {d.compared:,} compared cells" + (f"; {where}" if where else ""))
        lines += [f"  {line}" for line in changes]
        shown, _ = _capped(d.moved_cells, max_rows)
        for c in shown:
            lines.append(
                f"  MOVED   {c.variable} [{c.coords_text}]: "
                f"{cell_text(c.old)} -> {cell_text(c.new)}"
                f"  (diff {difference_text(c.difference)}"
                + (f", tol {c.tolerance:.1e})" if c.tolerance is not None else ")")
            )
        unlisted = d.moved - len(shown)
        if unlisted > 0:
            lines.append(f"  ... {unlisted:,} more moved cells (the largest are listed)")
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
    lines += _markdown_table(
        ("dataset", "result") + _COUNT_COLUMNS,
        "ll" + "r" * len(_COUNT_COLUMNS),
        [(f"`{_md(d.name)}`", f"**{d.result}**" if not d.ok else d.result) + _counts(d)
         for d in result.datasets],
    )

    moved = result.moved_cells()
    if moved:
        lines += ["", "#### Moved cells", ""]
        shown, _ = _capped(moved, max_rows)
        lines += _markdown_table(
            ("dataset", "variable", "coordinates", "old", "new", "difference", "tolerance"),
            "lllrrrr",
            [(f"`{_md(c.dataset)}`", f"`{_md(c.variable)}`", _md(c.coords_text),
              _md(cell_text(c.old)), _md(cell_text(c.new)), difference_text(c.difference),
              f"{c.tolerance:.1e}" if c.tolerance is not None else "")
             for c in shown],
        )

    total_moved = sum(d.moved for d in result.datasets)
    if moved and total_moved > len(shown):
        lines += ["", (f"{total_moved - len(shown):,} more moved cells are not listed "
                       f"(at most {result.max_cells} are kept, the largest first).")]
    structural = []
    for d in result.datasets:
        structural += [f"- `{_md(d.name)}`: {_md(line)}" for line in _change_lines(d)]
        if d.moved and d.where_max:
            structural.append(f"- `{_md(d.name)}`: {_md(_where_max(d))}")
    if structural:
        lines += ["", "#### Per dataset", ""] + structural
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
    parts = [f'<p class="diff-note">{e(note)}</p>' for note in result.notes]
    parts += [
        f'<p class="diff-summary {css}">{e(result.summary)}</p>',
        '<table class="diff-counts">',
        "<thead><tr><th>dataset</th><th>result</th>"
        + "".join(f"<th>{k}</th>" for k in _COUNT_COLUMNS)
        + "</tr></thead><tbody>",
    ]
    for d in result.datasets:
        parts.append(
            f'<tr class="{"ok" if d.ok else "changed"}"><td>{e(d.name)}</td><td>{e(d.result)}</td>'
            + "".join(f'<td class="num">{getattr(d, k):,}</td>' for k in _COUNT_COLUMNS)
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
        shown, _ = _capped(moved, max_rows)
        for c in shown:
            d = c.to_dict()
            parts.append(
                f"<tr><td>{e(c.dataset)}</td><td>{e(c.variable)}</td><td>{e(c.coords_text)}</td>"
                f'<td class="num">{e(d["old_text"])}</td><td class="num">{e(d["new_text"])}</td>'
                f'<td class="num">{e(d["difference_text"])}</td>'
                f'<td class="num">{e(d["tolerance_text"])}</td></tr>'
            )
        parts.append("</tbody></table>")
        total = sum(d.moved for d in result.datasets)
        if total > len(shown):
            parts.append(f"<p>{total - len(shown):,} more moved cells are not listed (the "
                         "largest are).</p>")
    notes = [(d.name, line) for d in result.datasets for line in _change_lines(d)]
    notes += [(d.name, _where_max(d)) for d in result.datasets if d.moved and d.where_max]
    if notes:
        parts.append('<ul class="diff-structure">')
        parts += [f"<li><code>{e(n)}</code>: {e(line)}</li>" for n, line in notes]
        parts.append("</ul>")
    return "\n".join(parts) + "\n"
