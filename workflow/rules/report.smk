# Figures and the HTML report (local rules: cheap, and they read many files).


localrules:
    plot_study,
    report,


def study_table(wildcards):
    """The comparison dataset of a study, when it has a printed table."""
    if CFG["studies"][wildcards.study]["published"]:
        return f"results/tables/{wildcards.study}.nc"
    return []


rule plot_study:
    input:
        study="results/studies/{study}.nc",
        table=study_table,
    output:
        "results/report/figures/{study}.svg",
    params:
        study=lambda w: CFG["studies"][w.study],
    log:
        "logs/plot_study/{study}.log",
    script:
        "../scripts/plot_study.py"


rule report:
    input:
        studies=expand("results/studies/{study}.nc", study=STUDIES),
        tables=[f"results/tables/{s}.nc" for s in STUDIES if CFG["studies"][s]["published"]],
        figures=expand("results/report/figures/{study}.svg", study=STUDIES),
        errata=CFG["errata"],
        changes="results/report/changes.json",
        changes_fragment="results/report/changes_fragment.html",
        templates=sorted(str(p) for p in Path(workflow.basedir, "report", "templates").glob("*")),
    output:
        index="results/report/index.html",
        changes="results/report/changes.html",
    params:
        cfg=CFG,
        config_hash=CONFIG_HASH,
        template_dir=str(Path(workflow.basedir, "report", "templates")),
    log:
        "logs/report.log",
    script:
        "../scripts/render_report.py"
