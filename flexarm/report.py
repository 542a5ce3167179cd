"""The HTML report: context from the workflow's datasets, figures, Jinja2 rendering.

Everything shown is read from the datasets the workflow wrote; the printed values come
from the comparison datasets (:mod:`flexarm.compare`), never into the computed ones.
"""

from __future__ import annotations

import importlib.metadata
import os
import platform
import subprocess
from pathlib import Path

import jinja2
import numpy as np

import flexarm

__all__ = ["provenance", "study_context", "errata_context", "plot_study", "render",
           "SCIENTIFIC_PACKAGES", "changes_context"]

SCIENTIFIC_PACKAGES = ("numpy", "scipy", "xarray", "netCDF4", "matplotlib", "jinja2", "PyYAML",
                       "snakemake")

_SYMBOL = {"alpha_m1": "α<sub>m1</sub>", "alpha_m2": "α<sub>m2</sub>", "alpha_M": "α<sub>M</sub>",
           "alpha_L": "α<sub>L</sub>", "chi": "χ"}
_PLAIN = {"alpha_m1": "α_m1", "alpha_m2": "α_m2", "alpha_M": "α_M", "alpha_L": "α_L", "chi": "χ"}


def symbol(name, html=True):
    """Display symbol of a parameter name."""
    return (_SYMBOL if html else _PLAIN).get(name, name)


def git_commit(cwd="."):
    """Commit hash of the working tree (``+dirty`` when it has uncommitted changes)."""
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=cwd, capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=cwd, capture_output=True, text=True, check=True).stdout.strip()
        return rev + ("+dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown (not a git checkout)"


def provenance(config_hash, commit=None):
    """Versions and identity of the run (no time, no absolute path)."""
    versions = {}
    for name in SCIENTIFIC_PACKAGES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return {
        "flexarm": flexarm.__version__,
        "commit": commit if commit is not None else git_commit(),
        "config_hash": config_hash,
        "python": platform.python_version(),
        "packages": versions,
    }


def _fmt(x, digits=6):
    return "—" if not np.isfinite(x) else f"{x:.{digits}f}"


def _fmt_diff(x):
    return "—" if not np.isfinite(x) else f"{x * 1e4:+.2f}"


def study_context(name, study_cfg, ds, cmp=None, figure=None):
    """Template context of one study: rows grouped per grid value.

    Each grid point gives a group of lines: the computed beta_bar of each model, and, where
    a printed row is compared with this point, the printed values and the signed
    differences (marked beyond tolerance).
    """
    varies = study_cfg["vary"]
    values = ds[varies[0]].values
    models = [str(m) for m in ds.model.values]
    n_modes = ds.sizes["mode"]
    printed_at = {}
    if cmp is not None:
        for i in range(cmp.sizes["row"]):
            printed_at.setdefault(float(cmp.compared_at[i]), []).append(i)
    groups = []
    for j, v in enumerate(values):
        lines = []
        rows = printed_at.get(float(v), [])
        for i in rows:
            lab = float(cmp.printed_label[i])
            note = str(cmp.erratum.values[i])
            lines.append({"kind": "printed", "label": f"printed (row {lab:g})" if note else "printed",
                          "erratum": note,
                          "cells": [{"text": _fmt(x, 4), "miss": False} for x in cmp.printed.values[i]]})
        for m in models:
            beta = ds.beta_bar.sel(model=m).values[j]
            lines.append({"kind": f"computed {m}", "label": m,
                          "cells": [{"text": _fmt(x), "miss": False} for x in beta]})
            for i in rows:
                d = cmp.difference.sel(model=m).values[i]
                ok = cmp.reproduced.sel(model=m).values[i]
                lines.append({"kind": f"diff {m}", "label": f"Δ {m} ×10⁴",
                              "cells": [{"text": _fmt_diff(x), "miss": not bool(k)}
                                        for x, k in zip(d, ok)]})
        groups.append({"value": f"{v:g}", "lines": lines})
    counts = {}
    if cmp is not None:
        for m in models:
            counts[m] = {"hit": int(cmp.reproduced.sel(model=m).sum()),
                         "total": int(cmp.printed.size),
                         "max": float(np.nanmax(np.abs(cmp.difference.sel(model=m).values)))}
    return {
        "id": name,
        "title": study_cfg["title"] or name,
        "caption": study_cfg["caption"],
        "varies": " = ".join(symbol(p) for p in varies),
        "fixed": ", ".join(f"{symbol(p)} = {v:g}" for p, v in study_cfg["fixed"].items()),
        "n_modes": n_modes,
        "groups": groups,
        "models": models,
        "counts": counts,
        "figure": figure,
        "npoints": len(values),
        "published": study_cfg["published"],
    }


def errata_context(errata, studies, comparisons, tolerance):
    """Evidence for each erratum, computed from this run's datasets."""
    out = []
    for e in errata:
        table = e["table"]
        name = next((n for n, s in studies.items() if s["cfg"]["published"] == table), None)
        item = {"kind": e["kind"], "table": table, "note": e.get("note", "").strip(),
                "study": name}
        if name is None:
            item["missing"] = f"no study in the config compares with {table}"
            out.append(item)
            continue
        ds, cmp = studies[name]["ds"], comparisons[name]
        if e["kind"] == "row_label":
            p = e["parameter"]
            lab = float(e["printed_label"])
            row = int(np.nonzero(np.isclose(cmp.printed_label.values, lab))[0][0])
            printed = cmp.printed.values[row]
            lines = [{"label": f"printed row {symbol(p)} = {lab:g}",
                      "cells": [_fmt(x, 4) for x in printed], "max": None}]
            for v in (lab, float(e["reproduced_by"])):
                hit = np.nonzero(np.isclose(ds[p].values, v))[0]
                if not hit.size:
                    lines.append({"label": f"computed at {symbol(p)} = {v:g}",
                                  "cells": ["not in the study's grid"], "max": None})
                    continue
                beta = ds.beta_bar.sel(model="published").values[hit[0], :len(printed)]
                dmax = float(np.max(np.abs(beta - printed)))
                lines.append({"label": f"computed at {symbol(p)} = {v:g} (published)",
                              "cells": [_fmt(x) for x in beta], "max": dmax,
                              "ok": dmax <= tolerance})
            item["lines"] = lines
        elif e["kind"] == "model_variant":
            rows = []
            for m in [str(x) for x in cmp.model.values]:
                d = cmp.difference.sel(model=m).values
                rows.append({"model": m, "hit": int(cmp.reproduced.sel(model=m).sum()),
                             "total": int(d.size), "max": float(np.nanmax(np.abs(d))),
                             "per_row": [float(np.nanmax(np.abs(r))) for r in d],
                             "labels": [f"{x:g}" for x in cmp.printed_label.values]})
            item["variants"] = rows
        out.append(item)
    return out


def plot_study(ds, study_cfg, out_path, cmp=None):
    """Figure of beta_bar_n against the varied parameter: both variants, printed markers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    matplotlib.rcParams["svg.hashsalt"] = "flexarm"
    p = study_cfg["vary"][0]
    x = ds[p].values
    order = np.argsort(x)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    styles = {"published": "-", "consistent": "--"}
    for m in ds.model.values:
        beta = ds.beta_bar.sel(model=m).values
        for n in range(beta.shape[1]):
            ax.plot(x[order], beta[order, n], styles.get(str(m), ":"),
                    color=colors[n % len(colors)], lw=1.3,
                    marker="." if len(x) < 30 else None, ms=4,
                    label=f"{m}" if n == 0 else None)
    if cmp is not None:
        ax.plot(np.repeat(cmp.compared_at.values, cmp.sizes["mode"]), cmp.printed.values.ravel(),
                "o", mfc="none", mec="k", ms=6, label="printed")
    ax.set_xlabel(" = ".join(symbol(q, html=False) for q in study_cfg["vary"]) + " [-]")
    ax.set_ylabel("β̄ₙ = βL₁ [-]")
    ax.set_title(study_cfg["title"] or "", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    Path(out_path).parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(out_path).with_name(Path(out_path).name + ".tmp")
    fig.savefig(tmp, format="svg", metadata={"Date": None, "Creator": "flexarm"})
    plt.close(fig)
    os.replace(tmp, out_path)


def changes_context(json_path, fragment_path):
    """Summary of the diff against the reference, for the report's pages."""
    import json

    data = json.loads(Path(json_path).read_text())
    if data.get("reference") is None:
        return {"reference": None, "summary": "no reference snapshot committed", "ok": True,
                "html": Path(fragment_path).read_text()}
    return {"reference": data["reference"], "summary": data.get("summary", ""),
            "ok": bool(data.get("ok")), "html": Path(fragment_path).read_text()}


def render(context, template_dir, out_path, template="index.html.j2"):
    """Render ``template`` from ``template_dir`` with ``context`` into ``out_path``."""
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(template_dir)),
                             autoescape=jinja2.select_autoescape(["html", "j2"]),
                             undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True)
    html = env.get_template(template).render(**context)
    out_path = Path(out_path)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_path.with_name(out_path.name + ".tmp")
    tmp.write_text(html)
    os.replace(tmp, out_path)
