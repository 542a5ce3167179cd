"""The mode-shape figures (Figs. 4-7): each one's dataset to NetCDF, then its plot (Snakemake
script; one job for all of them)."""

from flexarm.studies.figures import mode_shape_dataset
from flexarm.studies.io import open_dataset, write_netcdf
from flexarm.studies.workflow import logged
from flexarm.view.plots import plot_mode_shapes

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    for fig, grid, data, figure in zip(sm.params.figures, sm.params.grids, sm.output.data,
                                       sm.output.figures, strict=True):
        with log.phase("figures"):
            ds = mode_shape_dataset(grid, varies=fig["vary"], n_modes=fig["n_modes"],
                                    n_points=fig["n_points"], model=fig["model"])
            write_netcdf(ds, data)
        log(f"{dict(ds.sizes)} -> {data}")
        with log.phase("plot"), open_dataset(data) as ds:  # drawn from the file written
            plot_mode_shapes(ds, fig, figure)
        log(f"wrote {figure}")
