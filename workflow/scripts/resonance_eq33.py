"""Coefficients of eq. (33) as printed and consistent over alpha_L (Snakemake script)."""

from flexarm.studies.assumptions import eq33_dataset
from flexarm.studies.io import write_netcdf
from flexarm.studies.workflow import logged

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    ds = eq33_dataset(sm.params.res, sm.params.alpha_L)
    write_netcdf(ds, sm.output[0])
    log(f"{dict(ds.sizes)} -> {sm.output[0]}")
