# Eigenvalue studies: grid chunks -> solver jobs -> one merged dataset per study
# -> a comparison dataset against the printed table.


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


rule merge_study:
    input:
        study_chunks,
    output:
        "results/studies/{study}.nc",
    log:
        "logs/merge_study/{study}.log",
    benchmark:
        "results/benchmarks/merge_study/{study}.tsv"
    group:
        "study"
    threads: 1
    resources:
        mem_mb=study_mem_mb,
        runtime=1,  # 0.7 CPU s for the paper's studies
    params:
        code=CODE_HASH,
        grid=lambda w: grid_spec(w.study),
        title=lambda w: CFG["studies"][w.study]["title"] or w.study,
    script:
        "../scripts/merge_study.py"


rule compare_study:
    input:
        study="results/studies/{study}.nc",
        published=CFG["published_tables"],
        errata=CFG["errata"],
    output:
        "results/tables/{study}.nc",
    log:
        "logs/compare_study/{study}.log",
    benchmark:
        "results/benchmarks/compare_study/{study}.tsv"
    group:
        "study"
    threads: 1
    resources:
        mem_mb=JOB_MB + 200,  # 100 MB peak measured
        runtime=1,  # 0.8 CPU s
    params:
        code=CODE_HASH,
        table=lambda w: CFG["studies"][w.study]["published"],
        tolerance=CFG["tolerance"],
    script:
        "../scripts/compare_study.py"
