# Where the first two frequencies are 1:3 - the paper's internal resonance - over the
# rigidity ratio chi and the payload alpha_m2: a 400 x 400 product grid (160,000 points).
#
#   .venv/bin/snakemake --cores 2 --configfile config/examples/resonance_map.yaml --replace-workflow-config
#
# (--replace-workflow-config runs this study alone; without it the map is added to the
# paper's studies of config/config.yaml.) The report shows heat maps of beta_bar_1..6 over
# chi x alpha_m2 with the curve Omega_2/Omega_1 = 3 (Omega_n = beta_bar_n^2); the dataset is
# results/studies/resonance_map.nc, indexed by chi and alpha_m2:
#
#   ds = xr.open_dataset("results/studies/resonance_map.nc")
#   ds.beta_bar.sel(model="published", chi=2.0, alpha_m2=5.0, method="nearest")
studies:
  resonance_map:
    title: Where the first two frequencies are 1:3
    axes:
      chi: {start: 0.25, stop: 4, num: 400}
      alpha_m2: {start: 0, stop: 20, num: 400}
    fixed: {alpha_M: 1}
    models: [published]      # add continuum for maps of the difference from the continuum arm
    contours:                # Omega_2/Omega_1 = level, Omega_n = beta_bar_n^2
      - {modes: [2, 1], level: 3}    # the paper's 3:1 (the map says when it is not reached)
      - {modes: [2, 1], level: 4}

# Only the map: no mode-shape or resonance figures, and a reference of its own (none is
# committed, so the report says so instead of diffing against the paper's snapshot).
resonance:
  figures: {}
  check: {enabled: false}
reference: results/reference-resonance_map
