$schema: "https://json-schema.org/draft/2020-12/schema"
description: configuration of the apron / end-barrier study
type: object
properties:
  scene: {type: string}
  grid: {type: string}
  dp: {type: number, exclusiveMinimum: 0, maximum: 0.05}
  t_end: {type: number, exclusiveMinimum: 0}
  output_interval: {type: number, exclusiveMinimum: 0}
  analysis_window:
    type: array
    items: {type: number, minimum: 0}
    minItems: 2
    maxItems: 2
  realizations: {type: integer, minimum: 1}
  instants:
    type: array
    items: {type: number, minimum: 0}
  figure_of_merit:
    enum: [max_scour_depth, max_scour_depth_at_instant, eroded_area_at_instant]
  figure_of_merit_instant: {type: [number, "null"], minimum: 0}
  confidence: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
  equivalence_margin: {type: number, minimum: 0}
  claims:
    type: object
    properties:
      peak_time: {type: number, minimum: 0}
      time_band: {type: number, exclusiveMinimum: 0}
    required: [peak_time, time_band]
    additionalProperties: false
  refine:
    type: object
    properties:
      max_height_mm: {type: number, minimum: 0}
    required: [max_height_mm]
    additionalProperties: false
  profile_time: {type: number, minimum: 0}
  snapshot_times:
    type: array
    items: {type: number, minimum: 0}
    minItems: 1
  threads_per_case: {type: integer, minimum: 1}
  numba_cache_dir: {type: string, default: .snakemake/numba_cache}
  fill_last_round: {type: boolean}
  extra_set:
    type: array
    items: {type: string, pattern: "^[A-Za-z0-9_.]+=.+$"}
  resources:
    type: object
    properties:
      mem_mb: {type: integer, minimum: 100}
      runtime_min_per_case: {type: number, exclusiveMinimum: 0}
    required: [mem_mb, runtime_min_per_case]
  convergence:
    type: object
    properties:
      cases:
        type: array
        items: {type: array, items: {type: integer, minimum: 0}, minItems: 2, maxItems: 2}
      realizations: {type: integer, minimum: 1}
      dp_um:
        type: array
        items: {type: integer, minimum: 500}
        minItems: 3
      profile_time: {type: number, minimum: 0}
      formal_order: {type: number, exclusiveMinimum: 0}
      scour_reach: {type: number, exclusiveMinimum: 0}
      knobs:
        type: object
        properties:
          case: {type: array, items: {type: integer, minimum: 0}, minItems: 2, maxItems: 2}
          dp_um: {type: integer, minimum: 500}
          cfl: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 0.5}}
          coefsound: {type: array, items: {type: number, exclusiveMinimum: 0}}
          base:
            type: object
            properties:
              cfl: {type: number, exclusiveMinimum: 0, maximum: 0.5}
              coefsound: {type: number, exclusiveMinimum: 0}
            required: [cfl, coefsound]
            additionalProperties: false
        required: [case, dp_um, cfl, coefsound, base]
    required: [cases, realizations, dp_um, profile_time, formal_order, scour_reach, knobs]
required: [scene, grid, dp, t_end, output_interval, analysis_window, realizations, instants,
           figure_of_merit, figure_of_merit_instant, confidence, equivalence_margin, claims, refine, profile_time,
           snapshot_times, threads_per_case, fill_last_round, resources]
additionalProperties: false
