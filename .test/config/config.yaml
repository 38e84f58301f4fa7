# The test configuration (Snakemake's .test/ convention), an overlay of params/study.yaml:
# 2 x 2 cases, dp = 0.025, 0.3 s; the CI runs it (tests/test_workflow.py).
grid: .test/config/grid.tsv
dp: 0.025
t_end: 0.3
output_interval: 0.05
analysis_window: [0.0, 0.3]
profile_time: 0.3
snapshot_times: [0.1, 0.3]
realizations: 2
instants: [0.2, 0.3]
claims: {peak_time: 0.3, time_band: 0.05}
animation: {case: [500, 50], realization: 0, frame_interval: 0.05, fps: 5}
closures:  # two of the study's closures (the variants repeat params/study.yaml's)
  dp: null
  selected: [reference, wong_parker]
  variants:
    reference: []
    wong_parker: [sediment.bedload=wong_parker, sediment.bedload_threshold=law]
  effect_cases: [[500, 50], [500, 0]]
  effect_variants: [wong_parker, rest_speed_twice]
  one_at_a_time:  # one constant moved alone (the study's list is params/study.yaml's)
    rest_speed_twice: [sediment.rest_speed=0.01]
# the surface's refinement with a budget of one case (tests/test_workflow.py)
refine: {mode: surface, cases: 1, max_height_mm: 50}
# a tiny budget: one or two rounds of the 2 x 2 grid's runs (each a few core-seconds)
resolve: {budget_core_h: 0.004, max_realizations: 4, step: 1}
