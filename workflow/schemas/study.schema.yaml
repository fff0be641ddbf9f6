$schema: "https://json-schema.org/draft/2020-12/schema"
title: railride study sheet (config/studies/<name>.yaml)
description: >
  One row per scenario. Structure only: railride.studies.load_study checks the values
  (override names as for --set, point names, files) and names the scenario and key.
type: object
additionalProperties: false
required: [scenarios]
$defs:
  name: {type: string, pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"}
  numbers:
    type: object
    additionalProperties: {type: number}
  row:
    type: object
    properties:
      vehicle: {type: string, pattern: "\\.csv$"}
      modes: {type: string, pattern: "\\.([cC][sS][vV]|[uU][nN][vV]|[uU][fF][fF])$"}
      equipment: {type: string, pattern: "\\.csv$"}
      points: {type: string, pattern: "\\.csv$"}
      point_names:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string}
      spectrum: {type: string}
      coherence:
        anyOf:
          - {const: all}
          - {enum: [correlated, uncorrelated, partial]}
          - type: array
            minItems: 1
            uniqueItems: true
            items: {enum: [correlated, uncorrelated, partial]}
      speeds_kmh:
        anyOf:
          - {type: string, pattern: "^[0-9.]+:[0-9.]+:[0-9.]+$"}
          - type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, maximum: 600}
      definition: {enum: [band_rms_4_20, band_ms_4_20, wb_rms, wb_rms_iso, wb_rms_full, wb_rms_4_20, nmvz]}
      body: {enum: [flexible, rigid, rigid_no_roll, bending_only]}
      set: {$ref: "#/$defs/numbers"}
      move: {$ref: "#/$defs/numbers"}
properties:
  description: {type: string}
  grid:
    type: object
    additionalProperties: false
    properties:
      max_panel_hz: {type: number, exclusiveMinimum: 0}
      relative_panel: {type: number, exclusiveMinimum: 0}
      order: {type: integer, minimum: 1}
      refine: {type: integer, minimum: 0}
      zeta_limit: {type: number, exclusiveMinimum: 0}
  defaults:
    $ref: "#/$defs/row"
    unevaluatedProperties: false
  scenarios:
    type: array
    minItems: 1
    items:
      $ref: "#/$defs/row"
      required: [scenario]
      properties:
        scenario: {$ref: "#/$defs/name"}
      unevaluatedProperties: false
