$schema: "https://json-schema.org/draft/2020-12/schema"
description: configuration of the apron / end-barrier study (params/study.yaml)
type: object
properties:
  scene:
    type: string
    description: the scene of one case, a name (params/scenes/ first, then the packaged scenes) or a YAML file
  grid:
    type: string
    description: the study grid, a tab-separated file of apron_length_mm and barrier_height_mm (whole millimetres)
  dp:
    type: number
    exclusiveMinimum: 0
    maximum: 0.05
    description: particle spacing (m); the grid's lengths must be whole multiples of it
  t_end:
    type: number
    exclusiveMinimum: 0
    description: physical time simulated by every run (s)
  output_interval:
    type: number
    exclusiveMinimum: 0
    description: interval between the recorded instants of a run (s)
  analysis_window:
    type: array
    items: {type: number, minimum: 0}
    minItems: 2
    maxItems: 2
    description: "[start, end] over which the maximum scour depth is taken (s)"
  realizations:
    type: integer
    minimum: 1
    description: K, the runs per case differing only in a seeded perturbation of the initial particles
  instants:
    type: array
    items: {type: number, minimum: 0}
    description: instants at which S and the eroded area are also recorded (s)
  figure_of_merit:
    enum: [max_scour_depth, max_scour_depth_at_instant, eroded_area_at_instant]
    description: what the optimum and the claims rank cases by
  figure_of_merit_instant:
    type: [number, "null"]
    minimum: 0
    description: the instant of a *_at_instant figure of merit (s); null for max_scour_depth
  confidence:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    description: confidence level of the intervals, the optimum's set and the claims
  equivalence_margin:
    type: number
    minimum: 0
    description: cases or effects closer than this are not resolved, whatever the spread (m)
  design_margin:
    type: number
    exclusiveMinimum: 0
    default: 0.002
    description: cases whose 90 % interval of difference lies within +- this are equivalent (two one-sided tests; m)
  design_probability:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.9
    description: "a design is as good as the best when it lies within design_margin of the best with at least this probability (the recommended design, the design region; docs/uncertainty.md)"
  surface:
    type: object
    description: "the response surface of the figure of merit over (L, H) (docs/uncertainty.md): results/surface.nc and optimum.json's surface"
    default: {method: gp, points: [41, 41], draws: 2000, seed: 0}
    properties:
      method:
        enum: [gp, quadratic]
        description: "gp: a Gaussian process (squared-exponential kernel); quadratic: a Bayesian quadratic regression, the lower-order fallback"
      points:
        type: array
        items: {type: integer, minimum: 2, maximum: 201}
        minItems: 2
        maxItems: 2
        description: "[apron lengths, barrier heights] of the fine grid the surface is evaluated on, over the grid's box"
      draws:
        type: integer
        minimum: 100
        maximum: 100000
        description: joint posterior draws of the surface (the optimum's interval, the design region)
      seed:
        type: integer
        minimum: 0
        description: seed of the fit's restarts and of the draws
    required: [method, points, draws, seed]
    additionalProperties: false
  claims:
    type: object
    description: the reference study's claim on the timing of the deepest scour
    properties:
      peak_time:
        type: number
        minimum: 0
        description: the claimed time of the deepest scour (s)
      time_band:
        type: number
        exclusiveMinimum: 0
        description: how close to peak_time counts as near it (s)
    required: [peak_time, time_band]
    additionalProperties: false
  refine:
    type: object
    description: "snakemake refine: the cases added between the best ones"
    properties:
      max_height_mm:
        type: number
        minimum: 0
        description: "mode midpoints: barrier heights are refined up to this one (mm)"
      mode:
        enum: [midpoints, surface]
        default: surface
        description: "midpoints: cases half way between the grid points around the best; surface: the cases whose membership of the design region the response surface knows least (docs/uncertainty.md)"
      cases:
        type: integer
        minimum: 1
        maximum: 20
        default: 2
        description: "mode surface: the cases added (each with the study's K realizations)"
    required: [max_height_mm]
    additionalProperties: false
  profile_time:
    type: number
    minimum: 0
    description: instant of the bed profiles of Fig 7 (s)
  snapshot_times:
    type: array
    items: {type: number, minimum: 0}
    minItems: 1
    description: instants of the snapshots of Fig 5/6 (s)
  allow_long_runs:
    type: boolean
    default: false
    description: "run a case whose estimated cost exceeds 20 runs of the default study's (the solver refuses it otherwise: dam_scour/cost.py)"
  threads_per_case:
    type: integer
    minimum: 1
    description: Numba threads of one run
  numba_cache_dir:
    type: string
    default: .snakemake/numba_cache
    description: folder of the jobs' compiled kernels (on a cluster, one every node can write)
  fill_last_round:
    type: boolean
    description: the runs of a last round that the grid leaves short share all cores
  extra_set:
    type: array
    items: {type: string, pattern: "^[A-Za-z0-9_.]+=.+$"}
    description: further scene settings (key=value, SI units) for every run
  animation:
    type: object
    description: "snakemake animation: one realization of one case as a GIF"
    default: {case: [500, 25], realization: 0, frame_interval: 0.02, fps: 15}
    properties:
      case:
        type: array
        items: {type: integer, minimum: 0}
        minItems: 2
        maxItems: 2
        description: "[apron length, barrier height] (mm)"
      realization:
        type: integer
        minimum: 0
        description: which realization (its seed is the study's)
      frame_interval:
        type: number
        exclusiveMinimum: 0
        description: physical time between frames (s)
      fps:
        type: number
        exclusiveMinimum: 0
        description: frames per second of the GIF
    required: [case, realization, frame_interval, fps]
    additionalProperties: false
  max_runs:
    type: integer
    minimum: 1
    default: 1000
    description: a study of more runs than this is refused unless allow_large is true
  allow_large:
    type: boolean
    default: false
    description: run a study of more than max_runs runs
  resources:
    type: object
    description: what every run asks of a scheduler
    properties:
      mem_mb:
        type: integer
        minimum: 100
        description: memory of one run (MB)
      runtime_min_per_case:
        type: number
        exclusiveMinimum: 0
        description: wall-time limit of one run (min)
    required: [mem_mb, runtime_min_per_case]
  answer_with_closures:
    type: boolean
    default: false
    description: results/answer.md leads with the claims under every closure; the default target then runs the closure study (about ten times the study)
  resolve:
    type: object
    description: "snakemake resolve: rounds of more realizations for the cases whose standing against the least is not resolved (docs/uncertainty.md)"
    default: {budget_core_h: 1.0, max_realizations: 9, step: 2}
    properties:
      budget_core_h: {type: number, minimum: 0, description: core-hours the added runs may take (the study's own runs are not counted)}
      max_realizations: {type: integer, minimum: 2, description: the most realizations a case gets}
      step: {type: integer, minimum: 1, description: realizations added to a case per round}
    required: [budget_core_h, max_realizations, step]
    additionalProperties: false
  cost:
    type: object
    description: "the cost rule of the recommended design (docs/uncertainty.md): cost = per_m_apron L + per_m_barrier_height H"
    default: {per_m_apron: 0.1, per_m_barrier_height: 0.1, units: m2}
    properties:
      per_m_apron: {type: number, minimum: 0, description: cost per metre of apron length}
      per_m_barrier_height: {type: number, minimum: 0, description: cost per metre of barrier height}
      units: {type: string, description: "the cost's unit (m2: the cross-section built)"}
    required: [per_m_apron, per_m_barrier_height]
    additionalProperties: false
  closures:
    type: object
    description: "snakemake closures: the study grid under each closure variant of the sediment model (docs/closures.md)"
    default: {dp: null, selected: null, variants: {reference: []}, effect_cases: [[500, 25], [500, 0]], effect_variants: null, one_at_a_time: {}}
    properties:
      dp:
        type: [number, "null"]
        exclusiveMinimum: 0
        description: particle spacing of the closure runs (m); null is the study's dp
      variants:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
        additionalProperties:
          type: array
          items: {type: string, pattern: "^[a-z_][a-z0-9_.]*=.+$"}
        description: "name: the --set key=value list of that closure (the first is the reference; an empty list at the study's dp is the study itself)"
      selected:
        type: [array, "null"]
        items: {type: string}
        minItems: 1
        description: the variants to run, in this order (the first is the reference); null runs every variant
      effect_cases:
        type: array
        items: {type: array, items: {type: integer, minimum: 0}, minItems: 2, maxItems: 2}
        minItems: 1
        default: [[500, 25], [500, 0]]
        description: "snakemake closure_effects: the cases, [apron length, barrier height] (mm), on which each variant's one-at-a-time effect on the figure of merit is measured"
      effect_variants:
        type: [array, "null"]
        items: {type: string}
        default: null
        description: the variants and moved constants closure_effects measures (after the reference); null measures all of them
      one_at_a_time:
        type: object
        default: {}
        propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
        additionalProperties:
          type: array
          minItems: 1
          items: {type: string, pattern: "^[a-z_][a-z0-9_.]*=.+$"}
        description: "name: the --set list of one constant moved alone (closure_effects only; not a closure of the study)"
    required: [dp, variants]
    additionalProperties: false
  flume:
    type: object
    description: "snakemake flume_check: measured flume runs as the uniform_flume scene"
    properties:
      runs:
        type: array
        items: {type: integer}
        minItems: 1
        description: run IDs of the packaged Meyer-Peter & Mueller (1948) flume runs
      dp:
        type: number
        exclusiveMinimum: 0
        description: particle spacing of the flume runs (m)
      admission_runs:
        type: array
        items: {type: integer}
        minItems: 1
        description: "snakemake flume_admission: the runs every closure variant is scored on (flume.runs for the full rule)"
    additionalProperties: false
  convergence:
    type: object
    description: "snakemake convergence: the resolution ladder and the time-step, sound-speed and smoothing-length knobs"
    properties:
      cases:
        type: array
        items: {type: array, items: {type: integer, minimum: 0}, minItems: 2, maxItems: 2}
        description: the ladder's cases, [apron length, barrier height] (mm)
      realizations:
        type: integer
        minimum: 1
        description: K per level and per knob setting
      dp_um:
        type: array
        items: {type: integer, minimum: 500}
        minItems: 3
        description: the ladder's particle spacings (um); a level the lattice cannot hold a barrier on is skipped
      profile_time:
        type: number
        minimum: 0
        description: instant of the bed profiles compared between levels (s)
      formal_order:
        type: number
        exclusiveMinimum: 0
        description: formal order of the discretisation, for the GCI's factor of safety
      scour_reach:
        type: number
        exclusiveMinimum: 0
        description: reach downstream of the apron end over which bed profiles are compared (m)
      knobs:
        type: object
        description: the time-step (CFL), sound-speed and smoothing-length knobs at one case and dp
        properties:
          case:
            type: array
            items: {type: integer, minimum: 0}
            minItems: 2
            maxItems: 2
            description: "[apron length, barrier height] (mm)"
          dp_um:
            type: integer
            minimum: 500
            description: particle spacing of the knob runs (um)
          cfl:
            type: array
            items: {type: number, exclusiveMinimum: 0, maximum: 0.7}
            description: the CFL factors tried
          coefsound:
            type: array
            items: {type: number, exclusiveMinimum: 0}
            description: the sound-speed factors tried (c0 = coefsound sqrt(g H0))
          coefh:
            type: array
            items: {type: number, minimum: 0.75, maximum: 2.0}
            description: the smoothing-length factors tried (h = coefh sqrt(2) dp); optional
          base:
            type: object
            description: the setting each knob varies around (the scene's)
            properties:
              cfl:
                type: number
                exclusiveMinimum: 0
                maximum: 0.7
                description: the base CFL factor
              coefsound:
                type: number
                exclusiveMinimum: 0
                description: the base sound-speed factor
              coefh:
                type: number
                minimum: 0.75
                maximum: 2.0
                description: the base smoothing-length factor (1 unless set)
            required: [cfl, coefsound]
            additionalProperties: false
        required: [case, dp_um, cfl, coefsound, base]
    required: [cases, realizations, dp_um, profile_time, formal_order, scour_reach, knobs]
required: [scene, grid, dp, t_end, output_interval, analysis_window, realizations, instants,
           figure_of_merit, figure_of_merit_instant, confidence, equivalence_margin, claims, refine, profile_time,
           snapshot_times, threads_per_case, fill_last_round, resources]
additionalProperties: false
