# How the Snakemake workflow catalog shows this workflow's usage
# (https://snakemake.github.io/snakemake-workflow-catalog, "Standardized usage").
usage:
  mandatory-flags:
    desc: >-
      The jobs import the flexarm Python package, installed with pip from the repository
      (python3.11 -m venv .venv && .venv/bin/pip install -c requirements.lock .). Run
      snakemake from the repository's root, or elsewhere as snakemake -s
      CLONE/workflow/Snakefile --directory DIR, where DIR holds config/config.yaml and the
      files it names. No flag beyond --cores is needed.
    flags: []
  # No conda environment or container: flexarm is installed with pip from requirements.lock
  # (README, "Why there is no conda environment").
  software-stack-deployment:
    conda: false
    apptainer: false
    apptainer+conda: false
  # The HTML report is a rule of the workflow (results/report/index.html); the figures and
  # the report are also report() outputs with captions, so `snakemake --report report.zip`
  # packages them with Snakemake's per-file provenance.
  report: true
