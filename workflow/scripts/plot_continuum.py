"""Plot paper-vs-continuum relative differences from their NetCDF datasets (Snakemake script)."""


from flexarm.studies.figures import continuum_difference
from flexarm.studies.io import open_dataset
from flexarm.studies.workflow import logged
from flexarm.view.plots import plot_continuum

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    data = []
    for path, title, varies in zip(sm.input, sm.params.titles, sm.params.varies, strict=True):
        with open_dataset(path) as ds:  # only beta_bar of two models is read
            data.append((title, varies, continuum_difference(ds).load()))
    plot_continuum(data, sm.output[0])
    log(f"wrote {sm.output[0]}")
