# The assumptions behind the report's verdicts, each a dataset: the orthogonality of the
# modes (the one-mode projection of eqs. 31-32), the mode normalisation of the resonance
# coefficients (Figs. 9-11), and the two variants of eq. (33).


rule orthogonality:
    output:
        "results/figures/orthogonality.nc",
    log:
        "logs/orthogonality.log",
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
    params:
        code=CODE_HASH,
        res=RES_PARAMS,
        alpha_L=RES["eq33_alpha_L"],
    script:
        "../scripts/resonance_eq33.py"
