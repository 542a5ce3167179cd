"""Write the snapshot of every reported dataset (Snakemake script)."""

from flexarm.regression.snapshot import write_snapshot
from flexarm.studies.io import open_dataset
from flexarm.studies.workflow import logged

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    # opened lazily: a large dataset is copied one variable at a time, never loaded whole
    datasets = {name: open_dataset(path) for name, path in sm.input.items()}
    try:
        manifest = write_snapshot(datasets, sm.output[0], config_hash=sm.params.config_hash,
                                  tolerances=sm.params.tolerances,
                                  text_cells=sm.params.text_cells)
    finally:
        for ds in datasets.values():
            ds.close()
    log(f"{len(datasets)} datasets -> {manifest}")
