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
