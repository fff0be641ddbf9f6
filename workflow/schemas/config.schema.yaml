$schema: "https://json-schema.org/draft/2020-12/schema"
title: railride workflow configuration (config/config.yaml)
description: >
  Every key is typed and bounded; unknown keys are rejected (additionalProperties false), so
  a misspelt or out-of-range value stops the run with a message naming the key.
type: object
additionalProperties: false

$defs:
  path_csv:
    type: string
    pattern: "\\.csv$"
  speed_kmh:
    type: number
    exclusiveMinimum: 0
    maximum: 600
  speeds_kmh:
    type: array
    minItems: 1
    uniqueItems: true
    items: {$ref: "#/$defs/speed_kmh"}
  frequency_hz:
    type: number
    exclusiveMinimum: 0
    maximum: 1000
  point_name:
    type: string
    pattern: "^[A-Za-z0-9_]+$"
  one_point:
    type: object
    additionalProperties: false
    required: [point]
    properties:
      point: {$ref: "#/$defs/point_name"}
  some_points:
    type: object
    additionalProperties: false
    required: [points]
    properties:
      points:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/point_name"}
  claim_id:
    type: string
    pattern: "^[A-Za-z0-9_]+$"
  point_with_claims:
    type: object
    additionalProperties: false
    required: [point]
    properties:
      point: {$ref: "#/$defs/point_name"}
      claims:
        description: ids of data/targets/claims.csv quoted on the figure
        type: array
        uniqueItems: true
        items: {$ref: "#/$defs/claim_id"}
  paper_value:
    type: object
    additionalProperties: false
    required: [claim, point, body, v_kmh]
    properties:
      claim: {$ref: "#/$defs/claim_id"}
      point: {$ref: "#/$defs/point_name"}
      body: {enum: [flexible, rigid, rigid_no_roll, bending_only]}
      v_kmh: {$ref: "#/$defs/speed_kmh"}

required: [vehicle, modes, points, spectrum, coherence, ride_index, grid, psd,
           fig03, fig04, fig05, fig07, fig08, fig09, fig10, fig11, fig12, fig13, fig14, fig15,
           fig16, ride, table3, readings]

properties:
  vehicle:
    description: vehicle parameter table (Table 2)
    $ref: "#/$defs/path_csv"
  modes:
    description: flexible car-body mode table
    $ref: "#/$defs/path_csv"
  points:
    description: floor-point table (Fig. 6)
    $ref: "#/$defs/path_csv"
  spectrum:
    description: track spectrum name (railride.track.by_name) or a CSV path
    anyOf:
      - enum: [paper_table1, fra1, fra2, fra3, fra4, fra5, fra6, german_low, german_high]
      - $ref: "#/$defs/path_csv"
  coherence:
    description: default rail coherence model
    enum: [correlated, uncorrelated, partial]
  ride_index:
    description: ride-index definition (railride.ride.DEFINITIONS)
    enum: [band_rms_4_20, band_ms_4_20, wb_rms, wb_rms_iso, wb_rms_full, wb_rms_4_20, nmvz]

  grid:
    description: options of railride.grid.peak_grid
    type: object
    additionalProperties: false
    required: [max_panel_hz, relative_panel, order, refine]
    properties:
      max_panel_hz: {type: number, exclusiveMinimum: 0, maximum: 5}
      relative_panel: {type: number, exclusiveMinimum: 0, maximum: 1}
      order: {type: integer, minimum: 1, maximum: 32}
      refine: {type: integer, minimum: 0, maximum: 12}

  psd:
    description: speed and band of the PSD figures (3-5, 7, 8, 10, 11)
    type: object
    additionalProperties: false
    required: [v_kmh, f_min_hz, f_max_hz]
    properties:
      v_kmh: {$ref: "#/$defs/speed_kmh"}
      f_min_hz: {$ref: "#/$defs/frequency_hz"}
      f_max_hz: {$ref: "#/$defs/frequency_hz"}

  fig03: {$ref: "#/$defs/point_with_claims"}
  fig04: {$ref: "#/$defs/point_with_claims"}
  fig05:
    type: object
    additionalProperties: false
    required: [point, speeds_kmh]
    properties:
      point: {$ref: "#/$defs/point_name"}
      speeds_kmh: {$ref: "#/$defs/speeds_kmh"}
  fig07: {$ref: "#/$defs/some_points"}
  fig08: {$ref: "#/$defs/some_points"}
  fig09:
    type: object
    additionalProperties: false
    required: [v_kmh, f_min_hz, f_max_hz, n_points]
    properties:
      v_kmh: {$ref: "#/$defs/speed_kmh"}
      f_min_hz: {$ref: "#/$defs/frequency_hz"}
      f_max_hz: {$ref: "#/$defs/frequency_hz"}
      n_points: {type: integer, minimum: 10, maximum: 100000}
  fig10: {$ref: "#/$defs/one_point"}
  fig11: {$ref: "#/$defs/some_points"}
  fig12: {$ref: "#/$defs/some_points"}
  fig13:
    type: object
    additionalProperties: false
    required: [points]
    properties:
      points: {$ref: "#/$defs/some_points/properties/points"}
      paper_values:
        description: the paper's quoted values marked on the figure (values from the claims table)
        type: array
        items: {$ref: "#/$defs/paper_value"}
  fig14: {$ref: "#/$defs/one_point"}
  fig15: {$ref: "#/$defs/some_points"}

  ride:
    type: object
    additionalProperties: false
    required: [f_min_hz, f_max_hz, speeds, marks_kmh]
    properties:
      f_min_hz: {type: number, exclusiveMinimum: 0, maximum: 0.4}
      f_max_hz: {type: number, minimum: 80, maximum: 1000}
      speeds:
        type: object
        additionalProperties: false
        required: [min_m_s, max_m_s, step_m_s, include_m_s]
        properties:
          min_m_s: {type: number, exclusiveMinimum: 0, maximum: 170}
          max_m_s: {type: number, exclusiveMinimum: 0, maximum: 170}
          step_m_s: {type: number, exclusiveMinimum: 0, maximum: 50}
          include_m_s:
            type: array
            items: {type: number, exclusiveMinimum: 0, maximum: 170}
      marks_kmh:
        type: array
        items: {$ref: "#/$defs/speed_kmh"}

  table3:
    type: object
    additionalProperties: false
    required: [speeds_kmh, f_max_hz, mode, tolerance_hz]
    properties:
      speeds_kmh: {$ref: "#/$defs/speeds_kmh"}
      f_max_hz: {$ref: "#/$defs/frequency_hz"}
      mode:
        type: object
        additionalProperties: false
        required: [kind, order]
        properties:
          kind: {enum: [bending, torsion]}
          order: {type: integer, minimum: 1, maximum: 20}
      tolerance_hz: {type: number, exclusiveMinimum: 0, maximum: 10}

  fig16:
    description: time-domain simulation vs frequency domain (not in the paper; railride.simulate)
    type: object
    additionalProperties: false
    required: [points, seed, f_min_hz, f_max_hz, psd, index]
    properties:
      points:
        type: array
        minItems: 1
        maxItems: 4
        uniqueItems: true
        items: {$ref: "#/$defs/point_name"}
      seed: {type: integer, minimum: 0}
      f_min_hz: {type: number, exclusiveMinimum: 0, maximum: 1}
      f_max_hz: {type: number, minimum: 30, maximum: 200}
      psd:
        type: object
        additionalProperties: false
        required: [v_kmh, record_s, segment_s, f_max_hz]
        properties:
          v_kmh: {$ref: "#/$defs/speed_kmh"}
          record_s: {type: number, minimum: 30, maximum: 7200}
          segment_s: {type: number, minimum: 5, maximum: 600}
          f_max_hz: {type: number, exclusiveMinimum: 0.5, maximum: 200}
      index:
        type: object
        additionalProperties: false
        required: [speeds_kmh, record_s, step_kmh]
        properties:
          speeds_kmh: {$ref: "#/$defs/speeds_kmh"}
          record_s: {type: number, minimum: 30, maximum: 7200}
          step_kmh: {type: number, exclusiveMinimum: 0, maximum: 50}

  readings:
    description: the readings scan (factors and levels are declared in railride.replication.readings)
    type: object
    additionalProperties: false
    required: [y_scan]
    properties:
      y_scan:
        description: side-wall y values (m) reported at the default reading
        type: object
        additionalProperties: false
        required: [min_m, max_m, step_m]
        properties:
          min_m: {type: number, minimum: 0, maximum: 5}
          max_m: {type: number, exclusiveMinimum: 0, maximum: 5}
          step_m: {type: number, exclusiveMinimum: 0, maximum: 5}
      figures_at:
        description: >-
          the reading the figures, Table 3 and Fig. 16 are computed at (railride.replication.readings.parse_reading):
          null = the configured files as they are; default; pipeline; or {factor: level}
          (the levels are checked against railride.replication.readings.FACTORS when the Snakefile loads)
        anyOf:
          - {type: "null"}
          - {enum: [default, pipeline]}
          - type: object
            additionalProperties: false
            properties:
              direction: {type: [string, number]}
              y_side_m: {type: [string, number]}
              cross_level: {type: [string, number]}
              amplitude: {type: [string, number]}
              bending_mass_ratio: {type: [string, number]}
              arm_b_m: {type: [string, number]}
              ride_index: {type: [string, number]}
              speed_step_m_s: {type: [string, number]}

  studies:
    description: Design studies (workflow/rules/studies.smk); not part of the default target.
    type: object
    additionalProperties: false
    properties:
      sheets:
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"}
      sensitivity: {type: string, pattern: "\\.ya?ml$"}
      floor_map:
        type: object
        additionalProperties: false
        required: [speeds_kmh, coherence, half_width_m, dx_m, dy_m, coarse_m, tol_m]
        properties:
          speeds_kmh: {$ref: "#/$defs/speeds_kmh"}
          coherence: {enum: [correlated, uncorrelated, partial]}
          half_width_m: {type: number, exclusiveMinimum: 0, maximum: 5}
          dx_m: {type: number, exclusiveMinimum: 0, maximum: 10}
          dy_m: {type: number, exclusiveMinimum: 0, maximum: 5}
          coarse_m: {type: number, exclusiveMinimum: 0, maximum: 10}
          tol_m: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      charts:
        type: object
        additionalProperties: false
        required: [speeds_kmh, coherence, points, f_hz, zeta, bound]
        properties:
          speeds_kmh: {type: string, pattern: "^[0-9.]+:[0-9.]+:[0-9.]+$"}
          coherence: {enum: [correlated, uncorrelated, partial]}
          points:
            type: array
            minItems: 1
            uniqueItems: true
            items: {$ref: "#/$defs/point_name"}
          f_hz: {type: string, pattern: "^[0-9.]+:[0-9.]+:[0-9.]+$"}
          zeta:
            type: array
            minItems: 2
            items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          bound: {type: number, exclusiveMinimum: 0, maximum: 10}
