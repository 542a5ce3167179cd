"""Compare one study with its printed table (Snakemake script)."""

from flexarm.studies.compare import compare_study, load_errata, load_published
from flexarm.studies.io import open_dataset, write_netcdf
from flexarm.studies.workflow import logged

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    table = sm.params.table
    with open_dataset(sm.input.study) as ds:  # only the compared rows are read
        cmp = compare_study(ds, load_published(sm.input.published)[table], table=table,
                            errata=load_errata(sm.input.errata), tolerance=sm.params.tolerance)
    write_netcdf(cmp, sm.output[0])
    n = int(cmp["reproduced"].sel(model="published").sum()) if "published" in cmp.model else 0
    log(f"{table}: {n} of {cmp['printed'].size} printed cells within {sm.params.tolerance:g} "
        f"(published variant)")
