# flexarm: rebuild the paper's tables and figures and render the HTML report.
# `snakemake --cores 2` reproduces the paper; parameters live in config/config.yaml.


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/eigen.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/resonance.smk"
include: "workflow/rules/snapshot.smk"
include: "workflow/rules/report.smk"


rule all:
    input:
        "results/report/index.html",
