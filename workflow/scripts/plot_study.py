"""Figure of one eigenvalue study: curves (one axis) or heat maps (Snakemake script)."""

from flexarm.studies.io import open_dataset
from flexarm.studies.workflow import logged
from flexarm.view.plots import plot_study

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    cmp = open_dataset(sm.input.table) if sm.input.table else None
    with open_dataset(sm.input.study) as ds:  # read thinned, never whole
        plot_study(ds, sm.params.study, sm.output[0], cmp=cmp)
    log(f"wrote {sm.output[0]}")
