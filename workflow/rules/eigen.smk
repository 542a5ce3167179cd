# Eigenvalue studies. A small study (one job's worth of points, INLINE_POINTS in
# common.smk) is one job: solve, merge into the parameter-indexed dataset, compare with the
# printed table, plot. A larger one fans out to solver jobs (one per chunk of the grid and
# model) whose files its study job merges.


rule solve_chunk:
    output:
        "results/chunks/{study}/{model}/{chunk}.nc",
    log:
        "logs/solve_chunk/{study}/{model}/{chunk}.log",
    benchmark:
        "results/benchmarks/solve_chunk/{study}/{model}/{chunk}.tsv"
    wildcard_constraints:
        model="published|consistent|continuum",
        chunk=r"\d+",
    group:
        "solve"
    threads: 1
    resources:
        mem_mb=solve_mem_mb,
        runtime=solve_runtime,
    params:
        code=CODE_HASH,
        chunk=chunk_params,
    script:
        "../scripts/solve_chunk.py"


rule study_with_table:
    """A study with a printed table (config: `published`): its dataset, the comparison
    with the print, its figure."""
    input:
        chunks=study_chunks,
        published=CFG["published_tables"],
        errata=CFG["errata"],
    output:
        study="results/studies/{study}.nc",
        table="results/tables/{study}.nc",
        figure=report(
            "results/report/figures/study-{study}.svg",
            caption="../report/study.rst",
            category="Tables 1-5",
        ),
    log:
        "logs/study/{study}.log",
    benchmark:
        "results/benchmarks/study/{study}.tsv"
    wildcard_constraints:
        study=PRINTED_STUDIES,
    group:
        "study"
    threads: 1
    resources:
        mem_mb=study_mem_mb,
        runtime=study_runtime,
    params:
        **STUDY_PARAMS,
        table=lambda w: CFG["studies"][w.study]["published"],
        tolerance=CFG["tolerance"],
    script:
        "../scripts/study.py"


rule study:
    """A study without a printed table: its dataset and its figure."""
    input:
        chunks=study_chunks,
    output:
        study="results/studies/{study}.nc",
        figure=report(
            "results/report/figures/study-{study}.svg",
            caption="../report/study.rst",
            category="Tables 1-5",
        ),
    log:
        "logs/study/{study}.log",
    benchmark:
        "results/benchmarks/study/{study}.tsv"
    wildcard_constraints:
        study=UNPRINTED_STUDIES,
    group:
        "study"
    threads: 1
    resources:
        mem_mb=study_mem_mb,
        runtime=study_runtime,
    params:
        **STUDY_PARAMS,
    script:
        "../scripts/study.py"
