"""Render the HTML report from the workflow's datasets (Snakemake script)."""

import json
from pathlib import Path

from flexarm.regression.files import atomic_write
from flexarm.regression.snapshot import SnapshotError, read_manifest
from flexarm.studies.compare import load_errata, summary_counts
from flexarm.studies.figures import continuum_difference
from flexarm.studies.io import open_dataset
from flexarm.studies.shape_trends import shape_trend_table
from flexarm.studies.workflow import logged
from flexarm.view.report import (
    changes_context,
    continuum_context,
    eq33_context,
    errata_context,
    normalisation_context,
    orthogonality_context,
    provenance,
    render,
    resonance_context,
    shape_trends_context,
    shapes_context,
    snapshot_files,
    static_context,
    study_context,
    trace_links,
)

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    cfg = sm.params.cfg
    out = Path(sm.output.index)
    names = list(cfg["studies"])
    # studies are opened lazily: the report reads the points it shows, never a whole grid
    studies = {
        n: {"cfg": cfg["studies"][n], "ds": open_dataset(p)}
        for n, p in zip(names, sm.input.studies, strict=True)
    }
    comparisons = {Path(p).stem: open_dataset(p) for p in sm.input.tables}

    def rel(path):
        return Path(path).relative_to(out.parent).as_posix()

    traces = getattr(sm.params, "trace", None) or {}
    try:  # the snapshot is made before the report (its diff is on the page)
        snapshot = read_manifest(Path(sm.input.changes).parents[1] / "snapshot")["datasets"]
    except SnapshotError:
        snapshot = {}
    traces = {key: snapshot_files(items, snapshot) for key, items in traces.items()}

    def trace(key):
        return trace_links(traces.get(key, []), report_dir=out.parent.as_posix(),
                           commit=sm.params.commit, repository_url=cfg.get("repository_url"))

    def optional(name):
        """A dataset of the assumptions' sections, when the workflow provides it."""
        path = getattr(sm.input, name, None)
        return open_dataset(path) if path else None

    sections = []
    for n in names:
        fig = rel(sm.input.study_figures[names.index(n)])
        sec = study_context(n, cfg["studies"][n], studies[n]["ds"], comparisons.get(n),
                            figure=fig, max_rows=cfg["max_table_rows"])
        sec["trace"] = trace(f"study:{n}")
        sections.append(sec)
    hit, total = summary_counts(comparisons.values(), "published")
    hit_c, total_c = summary_counts(comparisons.values(), "consistent")
    hit_k, total_k = summary_counts(comparisons.values(), "continuum")

    shape_names = [Path(p).stem.removeprefix("shapes-") for p in sm.input.shapes]
    shape_ds = {n: open_dataset(p) for n, p in zip(shape_names, sm.input.shapes, strict=True)}
    shapes = []
    for n, f in zip(shape_names, sm.input.shape_figures, strict=True):
        sec = shapes_context(n, cfg["mode_shapes"][n], shape_ds[n], rel(f))
        sec["trace"] = trace(f"shapes:{n}")
        shapes.append(sec)
    shape_trends = shape_trends_context(shape_trend_table(
        {n: (cfg["mode_shapes"][n]["vary"], shape_ds[n]) for n in shape_names}))
    shape_trends["trace"] = trace("shape_trends")

    res_figs = [(Path(p).stem.removeprefix("resonance-"),
                 cfg["resonance"]["figures"][Path(p).stem.removeprefix("resonance-")],
                 open_dataset(p), rel(f))
                for p, f in zip(sm.input.resonance, sm.input.resonance_figures, strict=True)]
    check = ([open_dataset(sm.input.resonance_check[0]), open_dataset(sm.input.resonance_check[1]),
              rel(sm.input.resonance_check[2])] if sm.input.resonance_check else [])
    resonance = resonance_context(cfg["resonance"], res_figs, *check)
    for f in resonance["figures"]:
        f["trace"] = trace(f"resonance:{f['name']}")
    resonance["trends_trace"] = trace("trends")
    if resonance["check"]:
        resonance["check"]["trace"] = trace("check")

    static = static_context(open_dataset(sm.input.static), cfg["static_deflection"],
                            rel(sm.input.static_figure))
    static["trace"] = trace("static")
    continuum = continuum_context(
        [(s, cfg["studies"][s]["title"] or s, cfg["studies"][s].get("vary") or [],
          continuum_difference(studies[s]["ds"]).load())
         for s in names if {"published", "continuum"} <= set(cfg["studies"][s]["models"])],
        rel(sm.input.continuum_figure[0]) if sm.input.continuum_figure else None,
        max_rows=cfg["max_table_rows"])
    continuum["trace"] = trace("continuum")
    orthogonality = normalisation = eq33 = None
    if (ds := optional("orthogonality")) is not None:
        orthogonality = {**orthogonality_context(ds), "trace": trace("orthogonality")}
    if (ds := optional("normalisations")) is not None:
        normalisation = {**normalisation_context(ds, cfg["resonance"]),
                         "trace": trace("normalisation")}
    if (ds := optional("eq33")) is not None:
        eq33 = {**eq33_context(ds), "trace": trace("eq33")}
    errata = errata_context(load_errata(sm.input.errata), studies, comparisons, cfg["tolerance"])
    for e in errata:
        if e.get("study"):
            e["trace"] = trace(f"study:{e['study']}")
    changes = changes_context(sm.input.changes, sm.input.changes_fragment)

    context = {
        "tolerance": cfg["tolerance"],
        "count": {"hit": hit, "total": total, "hit_consistent": hit_c, "total_consistent": total_c,
                  "hit_continuum": hit_k, "total_continuum": total_k},
        "studies": sections,
        "errata": errata,
        "provenance": provenance(sm.params.config_hash, commit=sm.params.commit),
        "changes": changes,
        "static": static,
        "shapes": shapes,
        "shape_trends": shape_trends,
        "orthogonality": orthogonality,
        "resonance": resonance,
        "normalisation": normalisation,
        "eq33": eq33,
        "continuum": continuum,
    }
    render(context, sm.params.template_dir, out)
    render(context, sm.params.template_dir, sm.output.changes, template="changes.html.j2")
    summary = {"hit": hit, "total": total, "tolerance": cfg["tolerance"],
               "index": out.as_posix(), "changes": Path(sm.output.changes).as_posix(),
               "diff": changes["summary"], "diff_ok": bool(changes["ok"]),
               "trends_not_shown": resonance["n_fail"], "trends": resonance["n_claims"]}
    if getattr(sm.output, "summary", None):
        atomic_write(sm.output.summary, json.dumps(summary, indent=1, sort_keys=True) + "\n")
    log(f"{hit} of {total} printed cells reproduced within {cfg['tolerance']:g} -> {out}")
