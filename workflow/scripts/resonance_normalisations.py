"""Peak and jump measures of Figs. 9-11 under each mode normalisation (Snakemake script)."""

from flexarm.studies.assumptions import normalisation_dataset
from flexarm.studies.io import write_netcdf
from flexarm.studies.workflow import logged

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    ds = normalisation_dataset(sm.params.res, sm.params.normalisations)
    write_netcdf(ds, sm.output[0])
    log(f"{dict(ds.sizes)} -> {sm.output[0]}")
