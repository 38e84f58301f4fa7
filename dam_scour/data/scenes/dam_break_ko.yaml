name: dam_break_ko
description: >
  Collapse of a water column on a dry rigid floor, Koshizuka & Oka (1996) geometry:
  column of width L = column.width and height 2L against the upstream wall of a tank 4L
  long (docs/model.md section 9, case 2). Data: dam_scour/data/koshizuka_oka_1996_front.csv,
  T = t sqrt(2 g / L), Z = x_front / L. The gate is removed instantaneously at t = 0.
parameters:
  column: {width: 0.146, height: 2 * column.width}
tank: {length: 4 * column.width, height: 3 * column.width}
fluid:
  column: {phase: water, x: [0.0, column.width], z: [0.0, column.height]}
resolution: {dp: column.width / 40}
# CFL 0.6 (the default is 0.2), as the study case: the front follows Koshizuka & Oka as
# closely as at 0.2 (tests/test_validation_water.py; docs/performance.md)
physics: {cfl: 0.6, integrator: leapfrog}
time:
  t_end: 3.2 / sqrt(2 * 9.81 / column.width)   # T = 3.2, just past the last data point
  output_interval: 0.1 / sqrt(2 * 9.81 / column.width)
probe: {x: 3.9 * column.width, z: 0.0}
