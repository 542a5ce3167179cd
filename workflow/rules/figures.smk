# Figures 3-7 and the comparison with the continuum arm: a dataset per figure (NetCDF,
# under results/figures/; the continuum comparison reads the studies, which hold both
# models), then a plot of it (local rules).


localrules:
    plot_mode_shapes,
    plot_static,
    plot_continuum,


rule mode_shapes:
    output:
        "results/figures/shapes-{fig}.nc",
    log:
        "logs/mode_shapes/{fig}.log",
    benchmark:
        "results/benchmarks/mode_shapes/{fig}.tsv"
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=JOB_MB + 200,  # 138 MB peak measured
        runtime=1,  # 1.3-1.7 CPU s
    params:
        code=CODE_HASH,
        fig=lambda w: CFG["mode_shapes"][w.fig],
        grid=lambda w: {
            k: [float(x) for x in v]
            for k, v in fxconfig.study_grid(CFG["mode_shapes"][w.fig]).items()
        },
    script:
        "../scripts/mode_shapes.py"


rule static_deflection:
    output:
        "results/figures/static_deflection.nc",
    log:
        "logs/static_deflection.log",
    benchmark:
        "results/benchmarks/static_deflection.tsv"
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=JOB_MB + 200,  # 137 MB peak measured
        runtime=1,  # 1.7 CPU s
    params:
        code=CODE_HASH,
        cfg=CFG["static_deflection"],
    script:
        "../scripts/static_deflection.py"


rule plot_mode_shapes:
    input:
        "results/figures/shapes-{fig}.nc",
    output:
        report(
            "results/report/figures/shapes-{fig}.svg",
            caption="../report/shapes.rst",
            category="Figs. 3-7",
        ),
    log:
        "logs/plot_mode_shapes/{fig}.log",
    params:
        code=VIEW_HASH,
        fig=lambda w: CFG["mode_shapes"][w.fig],
        caption=lambda w: caption_rst(CFG["mode_shapes"][w.fig]["caption"]),
        correction=lambda w: caption_rst(CFG["mode_shapes"][w.fig]["correction"]),
    script:
        "../scripts/plot_mode_shapes.py"


rule plot_static:
    input:
        "results/figures/static_deflection.nc",
    output:
        report(
            "results/report/figures/static_deflection.svg",
            caption="../report/static.rst",
            category="Figs. 3-7",
        ),
    log:
        "logs/plot_static.log",
    params:
        code=VIEW_HASH,
        cfg=CFG["static_deflection"],
        caption=caption_rst(CFG["static_deflection"]["caption"]),
    script:
        "../scripts/plot_static.py"


rule plot_continuum:
    input:
        expand("results/studies/{study}.nc", study=CONTINUUM_STUDIES),
    output:
        report(
            "results/report/figures/continuum.svg",
            caption="../report/continuum.rst",
            category="Paper model vs. continuum model",
        ),
    log:
        "logs/plot_continuum.log",
    params:
        code=VIEW_HASH,
        titles=[CFG["studies"][s]["title"] or s for s in CONTINUUM_STUDIES],
        varies=[CFG["studies"][s]["vary"] for s in CONTINUUM_STUDIES],
    script:
        "../scripts/plot_continuum.py"
