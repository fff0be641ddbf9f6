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
      point: {description: "floor point (name in the points file)", $ref: "#/$defs/point_name"}
  some_points:
    type: object
    additionalProperties: false
    required: [points]
    properties:
      points:
        description: "floor points (names in the points file)"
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
      point: {description: "floor point (name in the points file)", $ref: "#/$defs/point_name"}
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
      claim: {description: "claim id in data/targets/claims.csv", $ref: "#/$defs/claim_id"}
      point: {description: "floor point of the value", $ref: "#/$defs/point_name"}
      body: {description: "car-body variant of the value", enum: [flexible, rigid, rigid_no_roll, bending_only]}
      v_kmh: {description: "speed of the value, km/h", $ref: "#/$defs/speed_kmh"}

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
      max_panel_hz: {description: "largest Gauss-Legendre panel width, Hz (railride.grid.peak_grid)", type: number, exclusiveMinimum: 0, maximum: 5}
      relative_panel: {description: "largest panel width relative to its frequency (-)", type: number, exclusiveMinimum: 0, maximum: 1}
      order: {description: "Gauss-Legendre nodes per panel", type: integer, minimum: 1, maximum: 32}
      refine: {description: "doublings of the refinement spacing away from each lightly damped pole", type: integer, minimum: 0, maximum: 12}

  psd:
    description: speed and band of the PSD figures (3-5, 7, 8, 10, 11)
    type: object
    additionalProperties: false
    required: [v_kmh, f_min_hz, f_max_hz]
    properties:
      v_kmh: {description: "train speed of the PSD figures, km/h", $ref: "#/$defs/speed_kmh"}
      f_min_hz: {description: "lowest frequency plotted, Hz", $ref: "#/$defs/frequency_hz"}
      f_max_hz: {description: "highest frequency plotted, Hz", $ref: "#/$defs/frequency_hz"}

  fig03: {description: "Fig. 3: PSD at one point, flexible and rigid body, with the paper's statements", $ref: "#/$defs/point_with_claims"}
  fig04: {description: "Fig. 4: PSD above the front bogie, flexible and rigid body", $ref: "#/$defs/point_with_claims"}
  fig05:
    description: "Fig. 5: PSD at one point at several speeds, with the averaging frequencies"
    type: object
    additionalProperties: false
    required: [point, speeds_kmh]
    properties:
      point: {description: "floor point (name in the points file)", $ref: "#/$defs/point_name"}
      speeds_kmh: {description: "speeds of the panels, km/h", $ref: "#/$defs/speeds_kmh"}
  fig07: {description: "Fig. 7: PSD at centre-line points", $ref: "#/$defs/some_points"}
  fig08: {description: "Fig. 8: PSD at side-wall points", $ref: "#/$defs/some_points"}
  fig09:
    description: "Fig. 9: coherence between the rails against wavelength and frequency"
    type: object
    additionalProperties: false
    required: [v_kmh, f_min_hz, f_max_hz, n_points]
    properties:
      v_kmh: {description: "speed of the frequency axis, km/h", $ref: "#/$defs/speed_kmh"}
      f_min_hz: {description: "lowest frequency, Hz", $ref: "#/$defs/frequency_hz"}
      f_max_hz: {description: "highest frequency, Hz", $ref: "#/$defs/frequency_hz"}
      n_points: {description: "number of frequencies (log-spaced)", type: integer, minimum: 10, maximum: 100000}
  fig10: {description: "Fig. 10: roll acceleration PSD at one point for the three coherence models", $ref: "#/$defs/one_point"}
  fig11: {description: "Fig. 11: vertical PSD at points for the three coherence models", $ref: "#/$defs/some_points"}
  fig12: {description: "Fig. 12: ride index against speed at centre-line points", $ref: "#/$defs/some_points"}
  fig13:
    description: "Fig. 13: ride index against speed at side-wall points, with the paper's values"
    type: object
    additionalProperties: false
    required: [points]
    properties:
      points: {description: "floor points (names in the points file)", $ref: "#/$defs/some_points/properties/points"}
      paper_values:
        description: the paper's quoted values marked on the figure (values from the claims table)
        type: array
        items: {$ref: "#/$defs/paper_value"}
  fig14: {description: "Fig. 14: ride index at one point, body variants (roll, torsion)", $ref: "#/$defs/one_point"}
  fig15: {description: "Fig. 15: ride index at points for the three coherence models", $ref: "#/$defs/some_points"}

  ride:
    description: "the ride-index sweeps of Figs. 12-15 and the validation"
    type: object
    additionalProperties: false
    required: [f_min_hz, f_max_hz, speeds, marks_kmh]
    properties:
      f_min_hz: {description: "lowest frequency of the response integral, Hz (covers every index definition)", type: number, exclusiveMinimum: 0, maximum: 0.4}
      f_max_hz: {description: "highest frequency of the response integral, Hz", type: number, minimum: 80, maximum: 1000}
      speeds:
        description: "the speed grid, m/s (railride.ride.speed_grid)"
        type: object
        additionalProperties: false
        required: [min_m_s, max_m_s, step_m_s, include_m_s]
        properties:
          min_m_s: {description: "lowest speed, m/s", type: number, exclusiveMinimum: 0, maximum: 170}
          max_m_s: {description: "highest speed, m/s", type: number, exclusiveMinimum: 0, maximum: 170}
          step_m_s: {description: "speed step, m/s", type: number, exclusiveMinimum: 0, maximum: 50}
          include_m_s:
            description: "speeds added to the grid, m/s (e.g. the paper's worst speed)"
            type: array
            items: {type: number, exclusiveMinimum: 0, maximum: 170}
      marks_kmh:
        description: "speeds marked on the plots, km/h"
        type: array
        items: {$ref: "#/$defs/speed_kmh"}

  table3:
    description: "Table 3: bogie-base and wheel-base averaging frequencies"
    type: object
    additionalProperties: false
    required: [speeds_kmh, f_max_hz, mode, tolerance_hz]
    properties:
      speeds_kmh: {description: "speeds of the rows, km/h", $ref: "#/$defs/speeds_kmh"}
      f_max_hz: {description: "highest averaging frequency listed, Hz", $ref: "#/$defs/frequency_hz"}
      mode:
        description: "the car-body mode the frequencies are compared with"
        type: object
        additionalProperties: false
        required: [kind, order]
        properties:
          kind: {description: "bending or torsion", enum: [bending, torsion]}
          order: {description: "order of the mode in the modes file (1 = first)", type: integer, minimum: 1, maximum: 20}
      tolerance_hz: {description: "a frequency within this of the mode is set in bold, Hz", type: number, exclusiveMinimum: 0, maximum: 10}

  fig16:
    description: time-domain simulation vs frequency domain (not in the paper; railride.simulate)
    type: object
    additionalProperties: false
    required: [points, seed, f_min_hz, f_max_hz, psd, index]
    properties:
      points:
        description: "floor points simulated (names in the points file)"
        type: array
        minItems: 1
        maxItems: 4
        uniqueItems: true
        items: {$ref: "#/$defs/point_name"}
      seed: {description: "seed of the track synthesis", type: integer, minimum: 0}
      f_min_hz: {description: "lowest track frequency synthesised, Hz", type: number, exclusiveMinimum: 0, maximum: 1}
      f_max_hz: {description: "highest track frequency synthesised, Hz", type: number, minimum: 30, maximum: 200}
      psd:
        description: "left panels: Welch PSD of one record against the analytic PSD"
        type: object
        additionalProperties: false
        required: [v_kmh, record_s, segment_s, f_max_hz]
        properties:
          v_kmh: {description: "speed of the record, km/h", $ref: "#/$defs/speed_kmh"}
          record_s: {description: "record length, s", type: number, minimum: 30, maximum: 7200}
          segment_s: {description: "Welch segment length, s (non-overlapping Hann segments)", type: number, minimum: 5, maximum: 600}
          f_max_hz: {description: "highest frequency plotted, Hz", type: number, exclusiveMinimum: 0.5, maximum: 200}
      index:
        description: "right panel: ride index of records against speed"
        type: object
        additionalProperties: false
        required: [speeds_kmh, record_s, step_kmh]
        properties:
          speeds_kmh: {description: "speeds simulated, km/h", $ref: "#/$defs/speeds_kmh"}
          record_s: {description: "record length at each speed, s", type: number, minimum: 30, maximum: 7200}
          step_kmh: {description: "speed step of the frequency-domain curve, km/h", type: number, exclusiveMinimum: 0, maximum: 50}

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
          min_m: {description: "smallest y, m", type: number, minimum: 0, maximum: 5}
          max_m: {description: "largest y, m", type: number, exclusiveMinimum: 0, maximum: 5}
          step_m: {description: "step of y, m", type: number, exclusiveMinimum: 0, maximum: 5}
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
        description: "design-study sheets, config/studies/<name>.yaml, each a target study_<name>"
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"}
      sensitivity: {description: "the sensitivity sheet (YAML); target sensitivity", type: string, pattern: "\\.ya?ml$"}
      floor_map:
        description: "target floor_map: the ride index over the floor and its worst point"
        type: object
        additionalProperties: false
        required: [speeds_kmh, coherence, half_width_m, dx_m, dy_m, coarse_m, tol_m]
        properties:
          speeds_kmh: {description: "speeds mapped, km/h", $ref: "#/$defs/speeds_kmh"}
          coherence: {description: "rail coherence model", enum: [correlated, uncorrelated, partial]}
          half_width_m: {description: "half-width of the floor mapped, m", type: number, exclusiveMinimum: 0, maximum: 5}
          dx_m: {description: "heat-map step along the car, m", type: number, exclusiveMinimum: 0, maximum: 10}
          dy_m: {description: "heat-map step across the car, m", type: number, exclusiveMinimum: 0, maximum: 5}
          coarse_m: {description: "coarse grid step of the worst-point search, m", type: number, exclusiveMinimum: 0, maximum: 10}
          tol_m: {description: "the worst point is located to this, m", type: number, exclusiveMinimum: 0, maximum: 0.1}
      charts:
        description: "target charts: design charts over the first bending mode x speed"
        type: object
        additionalProperties: false
        required: [speeds_kmh, coherence, points, f_hz, zeta, bound]
        properties:
          speeds_kmh: {description: "speeds, 'first:last:step' km/h", type: string, pattern: "^[0-9.]+:[0-9.]+:[0-9.]+$"}
          coherence: {description: "rail coherence model", enum: [correlated, uncorrelated, partial]}
          points:
            description: "candidate worst points (names in the points file)"
            type: array
            minItems: 1
            uniqueItems: true
            items: {$ref: "#/$defs/point_name"}
          f_hz: {description: "free-free first bending frequencies, 'first:last:step' Hz", type: string, pattern: "^[0-9.]+:[0-9.]+:[0-9.]+$"}
          zeta:
            description: "first bending damping ratios (-)"
            type: array
            minItems: 2
            items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          bound: {description: "flexible/rigid ratio bound of the minimum-frequency curve", type: number, exclusiveMinimum: 0, maximum: 10}
