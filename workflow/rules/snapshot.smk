# `snakemake diff`: the per-cell diff of the snapshot of every reported number (written with
# the report, rules/report.smk) against the accepted reference.


localrules:
    diff,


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
