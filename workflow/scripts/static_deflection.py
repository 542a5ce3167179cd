"""Static deflection under gravity (Fig. 3): dataset to NetCDF, then its plot (Snakemake
script)."""

from flexarm.studies.figures import static_dataset
from flexarm.studies.io import open_dataset, write_netcdf
from flexarm.studies.workflow import logged
from flexarm.view.plots import plot_static

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    c = sm.params.cfg
    with log.phase("figures"):
        ds = static_dataset(beam=c["beam"], cases=c["cases"], alpha_m1=c["alpha_m1"],
                            alpha_m2=c["alpha_m2"], gravity=c["gravity"],
                            n_points=c["n_points"], fem_elements=c["fem_elements"])
        write_netcdf(ds, sm.output.data)
    log(f"closed form vs FEM, max relative difference {float(ds.fem_rel_diff.max()):.2e}")
    with log.phase("plot"), open_dataset(sm.output.data) as ds:  # drawn from the file written
        plot_static(ds, c, sm.output.figure)
    log(f"wrote {sm.output.figure}")
