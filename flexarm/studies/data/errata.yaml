# Errata of the paper's printed tables, as data (notes: mathematics in $...$, TeX). Each
# record is evidence the report recomputes in every run; nothing here is a computed value.
#   kind: row_label      a printed row label that is reproduced by another parameter value:
#                        the printed row is compared with the computed row at reproduced_by.
#   kind: model_variant  a table reproduced only by one model variant (SPEC section 3).
#   kind: heading        a column heading garbled in the text extraction (no numbers change).
errata:
  - kind: row_label
    table: table5
    parameter: alpha_L
    printed_label: 0.75
    reproduced_by: 0.5
    note: >-
      The row printed as $\alpha_L = 0.75$ is reproduced by $\alpha_L = 0.5$;
      $\alpha_L = 0.75$ is far from it (SPEC.md section 3).
  - kind: model_variant
    table: table3
    parameter: chi
    reproduced_by_model: published
    note: >-
      Table 3 ($\chi$ varied) is reproduced only with the published joint-shear coupling
      $e_3 = \mu^3$; the consistent coupling $e_3 = \chi \mu^3$ moves every $\chi \ne 1$ row.
  - kind: heading
    table: table4
    note: The first column is headed “$\chi$” in the text extraction; by the caption it is $\alpha_M$.
  - kind: heading
    table: table5
    note: The first column is headed “$\chi$” in the text extraction; by the caption it is $\alpha_L$.
