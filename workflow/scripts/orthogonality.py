"""Mass-weighted cosines of the first modes, paper's model and continuum arm (Snakemake script)."""

from flexarm.studies.assumptions import orthogonality_dataset
from flexarm.studies.io import write_netcdf
from flexarm.studies.workflow import logged

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    ds = orthogonality_dataset(n_modes=sm.params.cfg["n_modes"])
    write_netcdf(ds, sm.output[0])
    log(f"largest off-diagonal cosine per case {ds.max_off_diagonal.values.tolist()} "
        f"-> {sm.output[0]}")
