name: inclined_layer
description: >
  A dry granular layer flowing down a rough incline (Pouliquen 1999; GDR MiDi 2004): a
  periodic layer layer.depth deep on a rigid no-slip floor, the plane tilted by
  incline.angle_deg (gravity g cos(theta) normal to the floor, g sin(theta) along it,
  physics.body_force_x), released from rest. Under a local friction law mu(I) it reaches
  Bagnold's steady profile, u(z) = (2/3) I(theta) sqrt(phi g cos(theta)) (h^(3/2) -
  (h - z)^(3/2)) / d with mu(I(theta)) = tan(theta) (docs/sediment_model.md, section 3a;
  tests/test_flow_law.py). Every grain flows, so none is held (unyielded: viscous, the
  law's own plateau).
parameters:
  incline: {angle_deg: 35.0}
  layer: {depth: 0.05}
  channel: {length: 0.2}
tank: {length: channel.length, height: 1.5 * layer.depth, periodic_x: true}
sediment: {material: pvc, unyielded: viscous, flow_law: mu_i}
fluid:
  layer: {phase: sediment, x: [0.0, tank.length], z: [0.0, layer.depth]}
resolution: {dp: 0.0025}
physics: {gravity: -9.81 * cos(radians(incline.angle_deg)),
          body_force_x: 9.81 * sin(radians(incline.angle_deg))}
# a 5 cm layer levels off in about 4 s under the law's regularisation plateau
time: {t_end: 4.0, output_interval: 0.1}
constraints:
  incline.angle_deg: 0 < incline.angle_deg < 60
  layer.depth: layer.depth > 0
