# A small config for tests/test_slurm.py, pinned here (tests never read config/config.yaml):
# the paper's Table 3 study for the published model (cut into chunks of 3 points so that the
# solver's group job holds two chunks), one mode-shape figure, one frequency-response
# figure and a short numerical check (two jobs per sweep direction). Every job is a job step
# that starts Snakemake (2.5-4.5 CPU s), so the config is as small as it can be and still
# show the groups, the sweep's chain and the comparison.
points_per_job: 3
studies:
  table3:
    title: Table 3
    caption: Variation of nondimensional eigenfrequency parameter with flexural rigidity ratio (chi)
    vary: [chi]
    values: [0.5, 0.75, 1, 1.25, 1.5, 2]
    published: table3
    models: [published]
mode_shapes:
  fig6:
    title: Fig. 6
    vary: [chi]
    values: [0.5, 2]
    n_modes: 2
resonance:
  n_points: 81
  figures:
    fig11: {title: Fig. 11, vary: chi, values: [1.0, 1.25]}
  check:
    sigma: {start: 1.5, stop: 1.6, num: 2}
    sigmas_per_job: 1
