"""Merge the sweep chunks of the numerical check, compare them with the perturbation curve
and draw the check (Snakemake script)."""

from flexarm.studies.figures import resonance_check_dataset
from flexarm.studies.io import open_dataset, write_netcdf
from flexarm.studies.workflow import logged
from flexarm.view.resonance_plots import plot_numerical_check

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    with log.phase("integrate"):
        check, curve = resonance_check_dataset(sm.params.res,
                                               [open_dataset(p) for p in sm.input.up],
                                               [open_dataset(p) for p in sm.input.down])
        write_netcdf(check, sm.output.check)
        write_netcdf(curve, sm.output.curve)
    log(f"max |relative error| {float(abs(check.relative_error).max()):.3f}")
    with log.phase("plot"):  # drawn from the files written, as any reader sees them
        check, curve = open_dataset(sm.output.check), open_dataset(sm.output.curve)
        up = check.sel(direction="up").dropna("sigma", how="all")
        down = check.sel(direction="down").dropna("sigma", how="all")
        plot_numerical_check(curve, up, down, sm.output.figure, title=sm.params.title)
    log(f"wrote {sm.output.figure}")
