# Figures 3-7 and the comparison with the continuum arm. One job computes the datasets of
# all the mode-shape figures (NetCDF, under results/figures/) and draws them; one the static
# deflection; the continuum comparison reads the studies, which hold both models.


localrules:
    plot_continuum,


if SHAPE_FIGURES:

    rule mode_shapes:
        output:
            data=expand("results/figures/shapes-{fig}.nc", fig=SHAPE_FIGURES),
            figures=report(
                expand("results/report/figures/shapes-{fig}.svg", fig=SHAPE_FIGURES),
                caption="../report/shapes.rst",
                category="Figs. 3-7",
            ),
        log:
            "logs/mode_shapes.log",
        benchmark:
            "results/benchmarks/mode_shapes.tsv"
        group:
            "figures"
        threads: 1
        resources:
            mem_mb=JOB_MB + 300,  # 164 MB peak measured
            runtime=1,  # 5.4 CPU s for Figs. 4-7
        params:
            code=VIEW_HASH,
            figures=[CFG["mode_shapes"][f] for f in SHAPE_FIGURES],
            grids=[
                {
                    k: [float(x) for x in v]
                    for k, v in fxconfig.study_grid(CFG["mode_shapes"][f]).items()
                }
                for f in SHAPE_FIGURES
            ],
            captions=[figure_caption(CFG["mode_shapes"][f]) for f in SHAPE_FIGURES],
        script:
            "../scripts/mode_shapes.py"


rule static_deflection:
    output:
        data="results/figures/static_deflection.nc",
        figure=report(
            "results/report/figures/static_deflection.svg",
            caption="../report/static.rst",
            category="Figs. 3-7",
        ),
    log:
        "logs/static_deflection.log",
    benchmark:
        "results/benchmarks/static_deflection.tsv"
    group:
        "figures"
    threads: 1
    resources:
        mem_mb=JOB_MB + 200,  # 153 MB peak measured
        runtime=1,  # 2.0 CPU s
    params:
        code=VIEW_HASH,
        cfg=CFG["static_deflection"],
        caption=caption_rst(CFG["static_deflection"]["caption"]),
    script:
        "../scripts/static_deflection.py"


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
