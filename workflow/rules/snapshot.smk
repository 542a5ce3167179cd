# A text snapshot of every reported number, and its diff against the accepted reference.


localrules:
    snapshot,
    diff_reference,
    diff,


def snapshot_inputs():
    """Every dataset behind a table or figure of the report, by snapshot name."""
    out = {f"study.{s}": f"results/studies/{s}.nc" for s in STUDIES}
    out.update(
        {f"table.{s}": f"results/tables/{s}.nc" for s in STUDIES if CFG["studies"][s]["published"]}
    )
    out.update({f"figure.shapes-{f}": f"results/figures/shapes-{f}.nc" for f in SHAPE_FIGURES})
    out["figure.static_deflection"] = "results/figures/static_deflection.nc"
    out.update({f"figure.continuum-{s}": f"results/figures/continuum-{s}.nc"
                for s in CONTINUUM_STUDIES})
    out.update({f"figure.resonance-{f}": f"results/figures/resonance-{f}.nc" for f in RES_FIGURES})
    if CHECK["enabled"]:
        out["figure.resonance-check"] = "results/figures/resonance-check.nc"
        out["figure.resonance-check-curve"] = "results/figures/resonance-check-curve.nc"
    return out


rule snapshot:
    input:
        **snapshot_inputs(),
    output:
        directory("results/snapshot"),
    params:
        code=CODE_HASH,
        config_hash=CONFIG_HASH,
        tolerances=CFG["tolerances"],
    log:
        "logs/snapshot.log",
    script:
        "../scripts/write_snapshot.py"


rule diff_reference:
    input:
        snapshot="results/snapshot",
        reference=[CFG["reference"]] if Path(CFG["reference"], "manifest.json").exists() else [],
    output:
        json="results/report/changes.json",
        fragment="results/report/changes_fragment.html",
    params:
        code=CODE_HASH,
    log:
        "logs/diff_reference.log",
    script:
        "../scripts/diff_reference.py"


rule diff:
    """`snakemake diff`: print the per-cell diff against the reference (fails if moved)."""
    input:
        snapshot="results/snapshot",
    params:
        reference=CFG["reference"],
    script:
        "../scripts/diff.py"
