name: uniform_flume
description: >
  Uniform open-channel flow over a sediment bed, as in a recirculating flume: a periodic
  channel channel.length long, water flow.depth deep over a bed bed_layer.thickness
  thick, driven along the bed by the weight component g S of a slope flow.slope
  (physics.body_force_x; the bed itself is drawn level, as the slope is small), started
  at rest. In steady uniform flow the bed carries the water's whole weight component,
  rho_w g h S a unit area (docs/validation.md, "The flume"). The grain is set per run
  (sediment.density, sediment.grain_diameter); dam_scour/analysis/flume.py sets them,
  the depth and the slope from the measured flume runs.
parameters:
  flow: {depth: 0.051, slope: 0.00638}
  bed_layer: {thickness: 0.03}
  channel: {length: 0.3}
tank: {length: channel.length, height: bed_layer.thickness + flow.depth + 0.03,
       periodic_x: true}
# the light grain of Meyer-Peter & Mueller's runs 1076-1084 (rho_s = 1250 kg/m3, d =
# 5.2 mm); porosity and friction angle are not reported there, so the PVC's are kept
sediment: {material: pvc, unyielded: rigid, density: 1250.0, grain_diameter: 0.0052}
fluid:
  bed: {phase: sediment, x: [0.0, tank.length], z: [0.0, bed_layer.thickness]}
  water: {phase: water, x: [0.0, tank.length],
          z: [bed_layer.thickness, bed_layer.thickness + flow.depth]}
# a measured depth need not be a whole number of particles: it is rounded to the lattice
# (up to 1.5 dp at dp 5 mm), and the check compares at the model's own depth
resolution: {dp: 0.005, max_rounding: 0.25}
# the leapfrog, as the study case; CFL 0.4, at which the flume's records were made
# (docs/validation/flume*.csv): the time step resolves no change of the study's scour
# from 0.1 to 0.7 (docs/performance.md)
physics: {cfl: 0.4, integrator: leapfrog, body_force_x: 9.81 * flow.slope}
time: {t_end: 24.0, output_interval: 0.5}
constraints:
  flow.slope: 0 < flow.slope < 0.05
  flow.depth: flow.depth > 0
