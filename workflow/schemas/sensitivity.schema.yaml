$schema: "https://json-schema.org/draft/2020-12/schema"
title: railride sensitivity sheet (config/studies/sensitivity.yaml)
description: >
  Structure only; railride.sensitivity.load_sheet checks the values (n a power of 2, parameter
  names as for --set) and names the key.
type: object
additionalProperties: false
required: [n, seed, shards, speeds_kmh, coherence, point_names, definition, confidence,
           n_resamples, parameters]
properties:
  description: {type: string}
  vehicle: {type: string}
  modes: {type: string}
  points: {type: string}
  equipment: {type: string}
  n: {type: integer, minimum: 2}
  seed: {type: integer, minimum: 0}
  shards: {type: integer, minimum: 1, maximum: 10000}
  speeds_kmh:
    type: array
    minItems: 1
    items: {type: number, exclusiveMinimum: 0, maximum: 600}
  coherence: {enum: [correlated, uncorrelated, partial]}
  point_names:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string}
  definition: {enum: [band_rms_4_20, band_ms_4_20, wb_rms, wb_rms_iso, wb_rms_full, wb_rms_4_20, nmvz]}
  confidence: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
  n_resamples: {type: integer, minimum: 10}
  grid:
    type: object
    additionalProperties: false
    properties:
      max_panel_hz: {type: number, exclusiveMinimum: 0}
      relative_panel: {type: number, exclusiveMinimum: 0}
      order: {type: integer, minimum: 1}
      refine: {type: integer, minimum: 0}
  parameters:
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [name, low, high, source]
      properties:
        name: {type: string}
        low: {type: number}
        high: {type: number}
        source: {type: string, minLength: 1}
