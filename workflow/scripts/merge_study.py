"""Merge the chunks of one study (all models) into its parameter-indexed dataset, streaming
chunk by chunk (Snakemake script)."""

from pathlib import Path

from flexarm.studies.grid import grid_of
from flexarm.studies.io import merge_study
from flexarm.studies.workflow import logged

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    chunks = {}
    for path in sm.input:  # results/chunks/{study}/{model}/{chunk}.nc
        chunks.setdefault(Path(path).parent.name, []).append(path)
    grid = grid_of(sm.params.grid)
    merge_study(chunks, grid, sm.output[0], study=sm.wildcards.study, title=sm.params.title,
                log=log)
    log(f"merged {len(sm.input)} chunks -> {sm.output[0]} ({', '.join(chunks)} x "
        f"{' x '.join(f'{d} {n}' for d, n in zip(grid.dims, grid.shape, strict=True))})")
