# Figures and the HTML report (local rules: cheap, and they read many files).


localrules:
    plot_study,
    report,


rule plot_study:
    input:
        study="results/studies/{study}.nc",
        table=study_table,
    output:
        report(
            "results/report/figures/study-{study}.svg",
            caption="../report/study.rst",
            category="Tables 1-5",
        ),
    log:
        "logs/plot_study/{study}.log",
    benchmark:
        "results/benchmarks/plot_study/{study}.tsv"
    params:
        code=VIEW_HASH,
        study=lambda w: CFG["studies"][w.study],
        caption=lambda w: caption_rst(CFG["studies"][w.study]["caption"]),
        correction=lambda w: caption_rst(CFG["studies"][w.study]["correction"]),
    script:
        "../scripts/plot_study.py"


rule report:
    input:
        studies=expand("results/studies/{study}.nc", study=STUDIES),
        tables=[f"results/tables/{s}.nc" for s in STUDIES if CFG["studies"][s]["published"]],
        study_figures=expand("results/report/figures/study-{study}.svg", study=STUDIES),
        shapes=expand("results/figures/shapes-{fig}.nc", fig=SHAPE_FIGURES),
        shape_figures=expand("results/report/figures/shapes-{fig}.svg", fig=SHAPE_FIGURES),
        static="results/figures/static_deflection.nc",
        static_figure="results/report/figures/static_deflection.svg",
        continuum_figure=["results/report/figures/continuum.svg"] if CONTINUUM_STUDIES else [],
        resonance=expand("results/figures/resonance-{fig}.nc", fig=RES_FIGURES),
        resonance_figures=expand("results/report/figures/resonance-{fig}.svg", fig=RES_FIGURES),
        resonance_check=(
            [
                "results/figures/resonance-check.nc",
                "results/figures/resonance-check-curve.nc",
                "results/report/figures/resonance-check.svg",
            ]
            if CHECK["enabled"]
            else []
        ),
        orthogonality=ASSUMPTIONS["figure.orthogonality"],
        normalisations=ASSUMPTIONS["figure.resonance-normalisations"],
        eq33=ASSUMPTIONS["figure.resonance-eq33"],
        errata=CFG["errata"],
        changes="results/report/changes.json",
        changes_fragment="results/report/changes_fragment.html",
        templates=sorted(str(p) for p in Path(REPO, "report", "templates").glob("*")),
    output:
        index=report(
            "results/report/index.html",
            caption="../report/report.rst",
            category="Report",
        ),
        changes="results/report/changes.html",
        summary="results/report/summary.json",
    log:
        "logs/report.log",
    benchmark:
        "results/benchmarks/report.tsv"
    params:
        code=VIEW_HASH,
        cfg=CFG,
        config_hash=CONFIG_HASH,
        commit=GIT_COMMIT,
        template_dir=lambda w, input: str(Path(input.templates[0]).parent),
        trace=lambda w: trace_items(),
    script:
        "../scripts/render_report.py"
