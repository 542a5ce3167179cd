# The 3:1 internal resonance: a dataset per frequency-response figure (Figs. 8-15), and the
# direct-integration check swept up and down in chunks (each chunk a job that continues
# from the previous chunk's final state).


localrules:
    plot_resonance,
    plot_resonance_check,


rule resonance_figure:
    output:
        "results/figures/resonance-{fig}.nc",
    log:
        "logs/resonance_figure/{fig}.log",
    benchmark:
        "results/benchmarks/resonance_figure/{fig}.tsv"
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=JOB_MB + 200,  # 142 MB peak measured
        runtime=1,  # 1.5-1.9 CPU s
    params:
        code=CODE_HASH,
        res=RES_PARAMS,
        fig=lambda w: RES["figures"][w.fig],
    script:
        "../scripts/resonance_figure.py"


rule resonance_sweep:
    input:
        state=previous_state,
    output:
        nc="results/resonance/sweep-{direction}/{chunk}.nc",
        state="results/resonance/sweep-{direction}/{chunk}.json",
    log:
        "logs/resonance_sweep/{direction}/{chunk}.log",
    benchmark:
        "results/benchmarks/resonance_sweep/{direction}/{chunk}.tsv"
    wildcard_constraints:
        direction="up|down",
        chunk=r"\d{4}",
    group:
        "sweep"
    threads: 1
    resources:
        mem_mb=JOB_MB + 300,  # 241 MB peak measured (numba and its compiled kernel)
        runtime=sweep_runtime,
    params:
        code=CODE_HASH,
        res=RES_PARAMS,
        sigmas=lambda w: SWEEP[w.direction][int(w.chunk)],
    script:
        "../scripts/resonance_sweep.py"


rule resonance_check:
    input:
        up=sweep_files("up"),
        down=sweep_files("down"),
    output:
        check="results/figures/resonance-check.nc",
        curve="results/figures/resonance-check-curve.nc",
    log:
        "logs/resonance_check.log",
    benchmark:
        "results/benchmarks/resonance_check.tsv"
    group:
        "sweep"
    threads: 1
    resources:
        mem_mb=JOB_MB + 200,  # 144 MB peak measured
        runtime=1,  # 1.8 CPU s
    params:
        code=CODE_HASH,
        res=RES_PARAMS,
    script:
        "../scripts/resonance_check.py"


rule plot_resonance:
    input:
        "results/figures/resonance-{fig}.nc",
    output:
        report(
            "results/report/figures/resonance-{fig}.svg",
            caption="../report/resonance.rst",
            category="Figs. 8-15",
        ),
    log:
        "logs/plot_resonance/{fig}.log",
    params:
        code=VIEW_HASH,
        fig=lambda w: RES["figures"][w.fig],
        caption=lambda w: caption_rst(RES["figures"][w.fig]["caption"]),
        correction=lambda w: caption_rst(RES["figures"][w.fig]["correction"]),
    script:
        "../scripts/plot_resonance.py"


rule plot_resonance_check:
    input:
        check="results/figures/resonance-check.nc",
        curve="results/figures/resonance-check-curve.nc",
    output:
        report(
            "results/report/figures/resonance-check.svg",
            caption="../report/resonance_check.rst",
            category="Figs. 8-15",
        ),
    log:
        "logs/plot_resonance_check.log",
    params:
        code=VIEW_HASH,
        title=CHECK["title"],
    script:
        "../scripts/plot_resonance_check.py"
