# The apron / end-barrier study (Parizadeh & Akbari 2022; README, docs/).
# Validated against workflow/schemas/config.schema.yaml; profiles in workflow/profiles/
# override the resolution and times (default: this file; paper: dp = 0.005; test: tiny).
scene: study_case
grid: params/study_grid.tsv          # apron length x barrier height, integer millimetres
# m; 25 mm / 3 to the float's precision, so that the grid's faces lie on the lattice:
# the smallest barrier is three particles tall, and the resolution ladder (README)
# agrees with its finest level within the spread from here on (0.0125, a third of
# the cost, reads S up to ~6 mm deeper with up to 3 x the spread)
dp: 0.008333333333333333
t_end: 2.0                           # s of physical time (docs/study.md)
output_interval: 0.05                # s
analysis_window: [0.0, 2.0]          # s; the max scour depth is the maximum over it
# Ensembles (docs/uncertainty.md): K runs per case differing only in a seeded initial
# perturbation of 1e-3 dp; statistics are over them
realizations: 3
instants: [1.2, 1.8]                 # s; S and the eroded area are also taken here (the paper's)
figure_of_merit: max_scour_depth     # what the optimum and the claims rank (docs/uncertainty.md)
figure_of_merit_instant: null        # s; for the *_at_instant figures of merit
confidence: 0.95                     # of the intervals, the optimum's set and the claims
# m; cases or effects closer than this are not resolved whatever the spread: a tenth of
# the paper's dp, the bed measure's accuracy (tests/test_bed_measure.py)
equivalence_margin: 0.0005
# m; two cases are equivalent when the 90 % interval of their difference lies within
# +- this (docs/uncertainty.md)
design_margin: 0.002
# a design is as good as the best when it is within design_margin of the best with at
# least this probability (the recommended design, the design region; docs/uncertainty.md)
design_probability: 0.9
# the response surface S(L, H) over the design space from every run (docs/uncertainty.md)
surface: {method: gp, points: [41, 41], draws: 2000, seed: 0}
# the cost of a design, by which the recommended case is the cheapest good one
# (docs/uncertainty.md): per metre of apron plus per metre of barrier height; these
# weights are the cross-section (m2) the study scene builds, the apron a floor block
# floor.level = 0.1 m thick and the barrier barrier.length = 0.1 m long
cost: {per_m_apron: 0.1, per_m_barrier_height: 0.1, units: m2}
claims: {peak_time: 1.2, time_band: 0.2}   # s; "maximum scour near 1.2 s" means within the band
# snakemake --cores 2 resolve (docs/uncertainty.md): rounds of `step` more realizations
# for the cases not yet different from or equivalent to the least, each case up to
# max_realizations, while the added runs' core-hours stay within budget_core_h (about
# 50 runs of the default study's dp per core-hour on the 2-core CI machine); the recommended
# design of every round by `cost`
resolve: {budget_core_h: 1.0, max_realizations: 9, step: 2}
# snakemake --cores 2 refine: mode surface adds `cases` where the response surface knows
# least whether they are in the design region; mode midpoints adds heights half way
# between the grid's up to max_height_mm and the apron length half way between the two
# best cases' (dam_scour/analysis/refinement.py)
refine: {mode: surface, cases: 2, max_height_mm: 50}
profile_time: 1.8                    # s; Fig 7 bed profiles (before the reflected wave)
snapshot_times: [1.2, 1.8]           # s; Fig 5/6 snapshots
threads_per_case: 1
# a run estimated past 20 runs of this study's dp (a finer dp, a slip of unit) is refused
# unless this is true (dam_scour/cost.py)
allow_long_runs: false
# compiled kernels of the jobs (NUMBA_CACHE_DIR): on a cluster, a folder every node
# can write; the installed package's own folder may be read-only there
numba_cache_dir: .snakemake/numba_cache
fill_last_round: true                # the cases of a round the grid leaves short share all cores
extra_set: []                        # further --set key=value for every case
# snakemake --cores 2 animation: one realization of one case with particle snapshots
animation: {case: [500, 25], realization: 0, frame_interval: 0.02, fps: 15}
resources:
  mem_mb: 1000
  runtime_min_per_case: 30
answer_with_closures: false         # answer.md leads with the claims under every closure
# snakemake --cores 2 closures: the grid under each closure variant of the sediment model
# (docs/closures.md), with the study's K and seeds; the first variant is the reference
closures:
  dp: null                           # m; null: the study's dp
  selected: null                     # the variants to run; null: all of them
  variants:
    reference: []
    mpm_own_threshold: [sediment.bedload_threshold=law]
    wong_parker: [sediment.bedload=wong_parker, sediment.bedload_threshold=law]
    nielsen: [sediment.bedload=nielsen, sediment.bedload_threshold=law]
    camenen_larson: [sediment.bedload=camenen_larson]
    quadratic_drag: [sediment.bed_shear=quadratic_drag]
    bedload_layer_half: [sediment.bedload_layer=0.005]
    bedload_layer_twice: [sediment.bedload_layer=0.02]
    shear_height_half: [sediment.shear_height=0.01]
    shear_height_twice: [sediment.shear_height=0.04]
    # the failure model: faces at the particle's scale, and a dense granular flow law
    # for released grains (docs/sediment_model.md sections 3a and 3b)
    particle_scale_faces: [sediment.face_rules=particle_scale]
    granular_flow: [sediment.flow_law=granular]
    # the bed as a rough wall: one log law for the water's resistance over the bed and
    # the stress the bed reads (docs/sediment_model.md section 4a)
    wall_function_bed: [sediment.bed_condition=wall_function]
  # the ledger's measured column (snakemake --cores 2 closure_effects, docs/closures.md):
  # every variant above and each constant below moved alone to an end of its range, on
  # these cases ([apron length, barrier height] in mm), against the reference
  effect_cases: [[500, 25], [500, 0]]
  effect_variants: null             # what closure_effects measures; null: all below and above
  one_at_a_time:
    porosity_low: [sediment.porosity=0.35]
    porosity_high: [sediment.porosity=0.45]
    friction_angle_low: [sediment.friction_angle_deg=28]
    friction_angle_high: [sediment.friction_angle_deg=35]
    bingham_viscosity_half: [sediment.bingham_viscosity=0.035]
    bingham_viscosity_twice: [sediment.bingham_viscosity=0.14]
    critical_shields_low: [sediment.critical_shields=0.03]
    critical_shields_high: [sediment.critical_shields=0.06]
    roughness_factor_low: [sediment.roughness_factor=2.0]
    roughness_factor_high: [sediment.roughness_factor=3.0]
    shear_cover_low: ["sediment.shear_cover=[0.125, 0.375]"]
    shear_cover_high: ["sediment.shear_cover=[0.5, 1.0]"]
    bedload_scope_bed: [sediment.bedload_scope=bed]
    settling_none: [sediment.settling=none]
    settling_drag_c1_high: [sediment.settling_drag_c1=24]
    settling_drag_c2_low: [sediment.settling_drag_c2=0.4]
    settling_drag_c2_high: [sediment.settling_drag_c2=1.2]
    hindered_exponent_high: [sediment.hindered_settling_exponent=4.65]
    unyielded_viscous: [sediment.unyielded=viscous]
    drucker_prager: [sediment.yield_criterion=drucker_prager]
    rest_speed_half: [sediment.rest_speed=0.0025]
    rest_speed_twice: [sediment.rest_speed=0.01]
    hold_ratio_half: [sediment.hold_ratio=0.125]
    hold_ratio_twice: [sediment.hold_ratio=0.5]
    stopping_none: [sediment.stopping=none]
    surface_smoothing_half: [sediment.surface_smoothing=0.01]
    surface_smoothing_twice: [sediment.surface_smoothing=0.04]
    bed_fraction_low: [sediment.bed_fraction=0.4]
    bed_fraction_high: [sediment.bed_fraction=0.6]
    suspension_fraction_low: [sediment.suspension_fraction=0.2]
    suspension_fraction_high: [sediment.suspension_fraction=0.4]
    released_mu0_half: [sediment.released_mu0_factor=25]
    released_mu0_twice: [sediment.released_mu0_factor=100]
# Speed against accuracy (snakemake --cores 2 convergence): a resolution ladder of two
# cases, and the time-step (CFL), sound-speed (coefsound) and smoothing-length (coefh)
# knobs at one dp. dp must
# keep the geometry on the lattice (0.1 m bed, 25 mm barrier: dp = 25 mm / k); levels
# with a barrier under two particles are skipped. The GCI is taken over the three
# finest levels, 12.5 / 8.33 / 5 mm (ratios 1.5 and 1.67): it divides their difference
# by r^p - 1, so close levels (6.25 / 5 mm, r = 1.25) amplify the realizations' noise
# (docs/uncertainty.md).
# The flume check (snakemake --cores 2 flume_check; docs/validation.md): measured runs of
# Meyer-Peter & Mueller (1948) as the uniform_flume scene. The nine light-material runs
# (rho_s = 1250 kg/m3) and seven sand runs of the same 5.2 mm grain, Shields stress
# 0.07-0.17; run IDs of dam_scour/data/meyer_peter_muller_1948_flume_runs.csv
flume:
  runs: [1076, 1077, 1078, 1079, 1080, 1081, 1082, 1083, 1084,
         1059, 1060, 1074, 1061, 1071, 1063, 1073]
  dp: 0.005
  # snakemake --cores 2 flume_admission: every closure variant (closures.variants) as the
  # flume check over these runs, the admission rule of docs/closures.md applied. The
  # light run 1083 alone is the fast version (a run a variant, about 10 min); the rule
  # itself asks for every run of flume.runs (about an hour of one core a variant)
  admission_runs: [1083]
convergence:
  cases: [[500, 25], [500, 0]]        # [apron length, barrier height] in mm
  realizations: 3                     # K per level: the ensemble spread beside the GCI
  dp_um: [20000, 12500, 8333, 5000]
  profile_time: 1.8
  # formal order of the SPH discretisation (Wendland C2 kernel, fixed h/dp) for the GCI's
  # factor-of-safety method (dam_scour/analysis/convergence.py)
  formal_order: 2.0
  # m downstream of the apron end over which bed_l2_scour_zone compares the bed profiles
  # (the scour hole, short of the end-wall run-up)
  scour_reach: 1.0
  knobs:
    case: [500, 25]
    dp_um: 12500
    cfl: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]
    coefsound: [10, 20, 40]
    coefh: [0.85, 0.92, 1.0]
    # the scene's setting, which each knob varies around; every setting runs K
    # (convergence.realizations) realizations and is judged against the most
    # conservative one (results/knobs_summary.csv)
    base: {cfl: 0.6, coefsound: 20, coefh: 1.0}
