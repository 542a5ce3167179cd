"""Solve one chunk of a study's grid and write it to NetCDF (Snakemake script).

The job's parameters are the study's grid description and the chunk's range of point
numbers: the grid's values are computed here, not planned by Snakemake.
"""

from flexarm.studies.grid import grid_of
from flexarm.studies.io import chunk_dataset, write_netcdf
from flexarm.studies.workflow import logged

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    chunk = sm.params.chunk
    grid = grid_of(chunk["grid"])
    start, stop = chunk["start"], chunk["stop"]
    log(f"{sm.wildcards.study}, {sm.wildcards.model} model: points {start:,} to {stop - 1:,} "
        f"of {grid.size:,} ({' x '.join(map(str, grid.shape))} over {', '.join(grid.dims)})")
    ds = chunk_dataset(grid, start, stop, model=sm.wildcards.model, n_modes=chunk["n_modes"],
                       study=sm.wildcards.study, log=log)
    write_netcdf(ds, sm.output[0])
    log(f"{ds.sizes['point']} points x {ds.sizes['mode']} modes -> {sm.output[0]}")
