# A small config for tests/test_slurm.py, pinned here (tests never read config/config.yaml):
# the paper's Table 3 study (as in config/config.yaml, cut into many chunks so that the
# solver's group jobs hold several chunks), one mode-shape figure, two frequency-response
# figures and a short numerical check (two jobs per sweep direction).
points_per_job: 2
studies:
  table3:
    title: Table 3
    caption: Variation of nondimensional eigenfrequency parameter with flexural rigidity ratio (chi)
    vary: [chi]
    values: [0.5, 0.75, 1, 1.25, 1.5, 2]
    published: table3
mode_shapes:
  fig6:
    title: Fig. 6
    vary: [chi]
    values: [0.5, 2]
    n_modes: 2
resonance:
  n_points: 81
  figures:
    fig8: {title: Fig. 8}
    fig11: {title: Fig. 11, vary: chi, values: [1.0, 1.25]}
  check:
    sigma: {start: 1.5, stop: 1.6, num: 2}
    sigmas_per_job: 1
