$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  flexarm workflow configuration. Every key has a description and a default; unknown keys
  are errors. Parameters are the paper's nondimensional groups (eq. 12), all [-].
type: object
additionalProperties: false
properties:
  points_per_job:
    description: >-
      Grid points solved by one Snakemake job (a study's grid is split into chunks of this
      size). A study may override it.
    type: integer
    minimum: 1
    default: 500
  tolerance:
    description: >-
      Absolute tolerance on beta_bar for calling a printed cell reproduced (Tables 1-2 are
      printed truncated to 4 decimals, Tables 3-5 rounded).
    type: number
    exclusiveMinimum: 0
    default: 1.0e-4
  published_tables:
    description: Path (relative to the working directory) of the transcribed printed tables.
    type: string
    minLength: 1
    default: data/published_tables.yaml
  errata:
    description: Path of the errata data (printed label -> value that reproduces it).
    type: string
    minLength: 1
    default: data/errata.yaml
  reference:
    description: >-
      The accepted snapshot of the results, diffed against every run ("Changes against the
      reference" in the report; `flexarm accept` rewrites it).
    type: string
    minLength: 1
    default: report/reference
  tolerances:
    description: >-
      Tolerances of `flexarm diff` against the reference: |new - old| <= atol + rtol |old|.
      `default` applies everywhere; `datasets` overrides per dataset (e.g. study.table1) and
      per variable.
    type: object
    additionalProperties: false
    default: {default: {atol: 1.0e-9, rtol: 1.0e-9}}
    properties:
      default:
        description: Tolerances of every dataset without its own.
        type: object
        additionalProperties: false
        default: {atol: 1.0e-9, rtol: 1.0e-9}
        properties:
          atol:
            description: Absolute tolerance.
            type: number
            minimum: 0
            default: 1.0e-9
          rtol:
            description: Relative tolerance.
            type: number
            minimum: 0
            default: 1.0e-9
      datasets:
        description: "Per-dataset tolerances: {name: {atol, rtol, variables: {name: {atol, rtol}}}}."
        type: object
        default: {}
  studies:
    description: >-
      Eigenvalue studies, one table each in the report. Keys are study names (letters,
      digits, underscores).
    type: object
    default: {}
    propertyNames:
      pattern: "^[A-Za-z][A-Za-z0-9_]*$"
    additionalProperties:
      $ref: "#/$defs/study"
$defs:
  parameter:
    type: string
    enum: [alpha_m1, alpha_m2, alpha_M, alpha_L, chi]
  study:
    type: object
    additionalProperties: false
    required: [vary, values]
    properties:
      title:
        description: Heading of the study's table in the report (default - the study name).
        type: string
        default: ""
      caption:
        description: Caption of the table (the paper's, for the paper's tables).
        type: string
        default: ""
      vary:
        description: >-
          Parameters set together to each grid value (Table 2 varies alpha_m1 and alpha_m2
          together).
        type: array
        minItems: 1
        uniqueItems: true
        items:
          $ref: "#/$defs/parameter"
      values:
        description: >-
          Grid values of the varied parameters: a list, or {start, stop, num} for num evenly
          spaced values from start to stop inclusive.
        oneOf:
          - type: array
            minItems: 1
            items:
              type: number
          - type: object
            additionalProperties: false
            required: [start, stop, num]
            properties:
              start:
                description: First grid value.
                type: number
              stop:
                description: Last grid value.
                type: number
              num:
                description: Number of grid values.
                type: integer
                minimum: 1
      fixed:
        description: Values of the parameters not varied (each defaults to 1).
        type: object
        additionalProperties: false
        default: {}
        properties:
          alpha_m1:
            description: Joint mass ratio m1/(rho1 A1 L1) [-], >= 0.
            type: number
            default: 1.0
          alpha_m2:
            description: Tip mass ratio m2/(rho1 A1 L1) [-], >= 0.
            type: number
            default: 1.0
          alpha_M:
            description: Mass density ratio rho2 A2/(rho1 A1) [-], > 0.
            type: number
            default: 1.0
          alpha_L:
            description: Length ratio L2/L1 [-], > 0.
            type: number
            default: 1.0
          chi:
            description: Flexural rigidity ratio E2 I2/(E1 I1) [-], > 0.
            type: number
            default: 1.0
      models:
        description: Model variants solved (published reproduces the print; consistent fixes the joint shear).
        type: array
        minItems: 1
        uniqueItems: true
        default: [published, consistent]
        items:
          type: string
          enum: [published, consistent]
      n_modes:
        description: Number of eigenvalues beta_bar_1..n per grid point.
        type: integer
        minimum: 1
        maximum: 40
        default: 6
      points_per_job:
        description: Overrides the top-level points_per_job for this study (0 - use the top-level value).
        type: integer
        minimum: 0
        default: 0
      published:
        description: >-
          Key of the printed table in published_tables to compare against ("" - none: the
          study is shown without printed values).
        type: string
        default: ""
