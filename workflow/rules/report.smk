# The HTML report, with the snapshot of every reported number and its diff against the
# accepted reference (a local rule: cheap, and it reads many files).


localrules:
    report,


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
        datasets=list(snapshot_inputs().values()),
        reference=reference_files(),
        templates=sorted(str(p) for p in Path(REPO, "report", "templates").glob("*")),
    output:
        snapshot=directory("results/snapshot"),
        changes_json="results/report/changes.json",
        changes_fragment="results/report/changes_fragment.html",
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
        datasets=list(snapshot_inputs()),
        tolerances=CFG["tolerances"],
        text_cells=CFG["snapshot_text_cells"],
        # a function, not the string: lint takes a path prefix of the inputs for a file
        reference=lambda wildcards: CFG["reference"],
        reference_state=reference_state(),
        max_cells=CFG["diff_max_cells"],
    script:
        "../scripts/report.py"
