# The assumptions behind the report's verdicts, each a dataset: the orthogonality of the
# modes (the one-mode projection of eqs. 31-32), the mode normalisation of the resonance
# coefficients (Figs. 9-11), and the two variants of eq. (33).


rule orthogonality:
    output:
        "results/figures/orthogonality.nc",
    log:
        "logs/orthogonality.log",
    benchmark:
        "results/benchmarks/orthogonality.tsv"
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=JOB_MB + 200,  # 139 MB peak measured
        runtime=1,  # 1.3 CPU s
    params:
        code=CODE_HASH,
        cfg=CFG["orthogonality"],
    script:
        "../scripts/orthogonality.py"


rule resonance_normalisations:
    output:
        "results/figures/resonance-normalisations.nc",
    log:
        "logs/resonance_normalisations.log",
    benchmark:
        "results/benchmarks/resonance_normalisations.tsv"
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=JOB_MB + 200,  # 141 MB peak measured
        runtime=1,  # 3.3 CPU s
    params:
        code=CODE_HASH,
        res={**RES_PARAMS, "figures": RES["figures"]},
        normalisations=RES["normalisations"],
    script:
        "../scripts/resonance_normalisations.py"


rule resonance_eq33:
    output:
        "results/figures/resonance-eq33.nc",
    log:
        "logs/resonance_eq33.log",
    benchmark:
        "results/benchmarks/resonance_eq33.tsv"
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=JOB_MB + 200,  # 141 MB peak measured
        runtime=1,  # 1.7 CPU s
    params:
        code=CODE_HASH,
        res=RES_PARAMS,
        alpha_L=RES["eq33_alpha_L"],
    script:
        "../scripts/resonance_eq33.py"
