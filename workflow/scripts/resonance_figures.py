"""The frequency-response figures (Figs. 8-15): each one's dataset to NetCDF, then its plot
(Snakemake script; one job for all of them)."""

from flexarm.studies.figures import resonance_figure_dataset
from flexarm.studies.io import open_dataset, write_netcdf
from flexarm.studies.workflow import logged
from flexarm.view.resonance_plots import plot_family, plot_fig8

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    for fig, data, figure in zip(sm.params.figures, sm.output.data, sm.output.figures,
                                 strict=True):
        with log.phase("figures"):
            ds = resonance_figure_dataset(sm.params.res, fig)
            write_netcdf(ds, data)
        log(f"{dict(ds.sizes)} -> {data}")
        with log.phase("plot"), open_dataset(data) as ds:  # drawn from the file written
            if fig["vary"]:
                plot_family(ds, figure, vary=fig["vary"], title=fig["title"])
            else:
                plot_fig8(ds, figure, title=fig["title"])
        log(f"wrote {figure}")
