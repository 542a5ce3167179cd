# flexarm workflow configuration. Every key is described, with its default, in
# workflow/schemas/config.schema.yaml. Parameters not varied by a study are 1.
points_per_job: 500
tolerance: 1.0e-4
published_tables: data/published_tables.yaml
errata: data/errata.yaml

studies:
  table1:
    title: Table 1
    caption: Variation of nondimensional eigenfrequency parameter with tip mass parameter (alpha_m2)
    vary: [alpha_m2]
    values: [0, 0.1, 0.2, 0.5, 1, 2, 5, 10, 15, 20]
    published: table1
  table2:
    title: Table 2
    caption: Variation of nondimensional eigenfrequency parameter with system mass parameter (alpha_m1 and alpha_m2)
    vary: [alpha_m1, alpha_m2]
    values: [0.1, 0.2, 0.5, 1, 2, 5, 10, 15, 20]
    published: table2
  table3:
    title: Table 3
    caption: Variation of nondimensional eigenfrequency parameter with flexural rigidity ratio (chi)
    vary: [chi]
    values: [0.5, 0.75, 1, 1.25, 1.5, 2]
    published: table3
  table4:
    title: Table 4
    caption: Variation of nondimensional eigenfrequency parameter with nondimensional mass density parameter (alpha_M)
    vary: [alpha_M]
    values: [0.5, 0.75, 1, 1.25, 1.5, 2]
    published: table4
  table5:
    title: Table 5
    caption: Variation of nondimensional eigenfrequency parameter with nondimensional length parameter (alpha_L)
    vary: [alpha_L]
    # 0.5 is not printed: it is the value that reproduces the row printed as 0.75 (data/errata.yaml).
    values: [0.25, 0.5, 0.75, 1, 1.25, 1.5]
    published: table5

# Figures 4-7: mode shapes. The paper does not give the values it drew: these are chosen
# from the tables' grids (low, the all-ones case, high) and the report says so.
mode_shapes:
  fig4:
    title: Fig. 4
    caption: First four mode of vibration of flexible two-link manipulator with tip mass
    note: All parameters 1 (as the paper states).
    vary: [alpha_m2]
    values: [1]
  fig5:
    title: Fig. 5
    caption: Effect of mass (alpha_m1 = alpha_m2) on eigenspectrums of two-link manipulator
    note: Chosen from Table 2's grid.
    vary: [alpha_m1, alpha_m2]
    values: [0.5, 1, 5]
  fig6:
    title: Fig. 6
    caption: Effect of flexural rigidity on first four eigenspectrums of flexible two-link manipulator
    note: Chosen from Table 3's grid (published variant).
    vary: [chi]
    values: [0.5, 1, 2]
  fig7:
    title: Fig. 7
    caption: Effect of mass density on first four mode shapes of flexible two-link manipulator
    note: Chosen from Table 4's grid.
    vary: [alpha_M]
    values: [0.5, 1, 2]

# Figure 3: static deflection under gravity (SPEC section 5). The paper does not state m1, m2.
static_deflection:
  title: Fig. 3
  caption: Static deflection of two-link manipulator
  beam: {L1: 0.35, L2: 0.35, b: 0.03, h: 0.003, rho: 7800.0}
  alpha_m1: 1.0
  alpha_m2: 1.0
  cases:
    - {label: "E1 I1 > E2 I2", E1: 2.0e+11, E2: 1.0e+11}
    - {label: "E1 I1 = E2 I2", E1: 2.0e+11, E2: 2.0e+11}
    - {label: "E1 I1 < E2 I2", E1: 1.0e+11, E2: 2.0e+11}
