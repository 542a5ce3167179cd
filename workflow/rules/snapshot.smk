# A text snapshot of every reported number, and its diff against the accepted reference.


localrules:
    snapshot,
    diff_reference,
    diff,


rule snapshot:
    input:
        **snapshot_inputs(),
    output:
        directory("results/snapshot"),
    log:
        "logs/snapshot.log",
    benchmark:
        "results/benchmarks/snapshot.tsv"
    params:
        code=VIEW_HASH,
        config_hash=CONFIG_HASH,
        tolerances=CFG["tolerances"],
        text_cells=CFG["snapshot_text_cells"],
    script:
        "../scripts/write_snapshot.py"


rule diff_reference:
    input:
        snapshot="results/snapshot",
        reference=reference_files(),
    output:
        json="results/report/changes.json",
        fragment="results/report/changes_fragment.html",
    log:
        "logs/diff_reference.log",
    benchmark:
        "results/benchmarks/diff_reference.tsv"
    params:
        code=VIEW_HASH,
        # a function, not the string: lint takes a path prefix of the inputs for a file
        reference=lambda wildcards: CFG["reference"],
        reference_state=reference_state(),
        max_cells=CFG["diff_max_cells"],
    script:
        "../scripts/diff_reference.py"


rule diff:
    """`snakemake diff`: print the per-cell diff against the reference (fails if moved)."""
    input:
        snapshot="results/snapshot",
    log:
        "logs/diff.log",
    params:
        reference=CFG["reference"],
    script:
        "../scripts/diff.py"
