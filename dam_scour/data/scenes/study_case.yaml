name: study_case
description: >
  One case of the apron / end-barrier study (docs/study.md): a 3.0 m closed tank; rigid floor
  flush with the bed top (z = floor.level) from the upstream wall to the end of the apron
  (x = dam.x + apron.length); a saturated PVC bed floor.level thick downstream of it; a
  water column dam.x long and column.height high behind the dam, gate removed at t = 0;
  a rigid barrier barrier.length long and barrier.height high standing on the last part
  of the apron (barrier.height = 0: no barrier, and no barrier particles exist).
parameters:
  dam: {x: 1.0}
  floor: {level: 0.10}
  column: {height: 0.35}
  apron: {length: 0.50}
  barrier: {height: 0.025, length: 0.10}
tank: {length: 3.0, height: 0.8}
# unyielded bed held at rest until the flow or a face steeper than phi releases it
# (docs/sediment_model.md); the regularised mu0 plateau (viscous) creeps
sediment: {material: pvc, unyielded: rigid}
solids:
  apron_floor: {x: [0.0, dam.x + apron.length], z: [0.0, floor.level]}
  barrier:
    x: [dam.x + apron.length - barrier.length, dam.x + apron.length]
    z: [floor.level, floor.level + barrier.height]
    optional: true
fluid:
  column: {phase: water, x: [0.0, dam.x], z: [floor.level, floor.level + column.height]}
  bed: {phase: sediment, x: [dam.x + apron.length, tank.length], z: [0.0, floor.level]}
# the bed measure (dam_scour/sediment/bed.py): S(t) and the areas over the first metre downstream of
# the apron end, short of the end-wall run-up (0.25 m from the wall at L = 0.75 m)
bed: {smoothing_length: 0.02, scour_reach: 1.0}
resolution: {dp: 0.01}
# CFL 0.6 (the default is 0.2; 0.7 is the largest accepted): neither the knob study
# (snakemake --cores 2 knobs) nor the paired runs at the study's dp resolve a change of
# this scene's scour from smaller CFLs, and the water's validation stays in its bands
# (docs/performance.md)
physics: {cfl: 0.6, integrator: leapfrog}
time: {t_end: 2.0, output_interval: 0.05}
probe: {x: 0.5 * dam.x, z: floor.level}
constraints:
  barrier.height: barrier.height >= 0
  barrier.length: 0 < barrier.length <= apron.length
  apron.length: 0 < apron.length < tank.length - dam.x - 2 * resolution.dp
