"""One chunk of the up- or down-sweep of the numerical check (Snakemake script)."""

from flexarm.studies.figures import resonance_sweep_chunk
from flexarm.studies.io import read_sweep_state, write_netcdf, write_sweep_state
from flexarm.studies.workflow import logged

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    state = read_sweep_state(str(sm.input.state)) if sm.input.state else None
    ds, final = resonance_sweep_chunk(sm.params.res, sm.params.sigmas,
                                      direction=sm.wildcards.direction, state=state)
    write_netcdf(ds, sm.output.nc)
    write_sweep_state(final, sm.output.state)
    log(f"sigma {sm.params.sigmas}: b = {[round(float(x), 6) for x in ds.b.values]}, "
        f"escaped {int(ds.escaped.sum())}, converged {int(ds.converged.sum())}")
