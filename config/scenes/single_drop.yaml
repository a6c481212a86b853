# Verification: one steel sphere dropped 50 mm onto the floor of a held box. The rebound
# speed over the impact speed is the achieved restitution. SI units.
name: single_drop
description: one 4 mm steel sphere dropped 50 mm on a steel floor, box fixed
assumptions:
  container.inner_size: tall enough for a 50 mm drop and its rebound
container:
  inner_size: [0.020, 0.020, 0.100]
  wall_material: steel_45Mn2
  excitation: {kind: fixed}
particles:
  material: steel_45Mn2
  diameter: 0.004
  positions: [[0.0, 0.0, 0.052]]
contact:
  restitution: {particle_particle: 0.7, particle_wall: 0.7}
effects:
  gravity: true
  friction: false
numerics:
  timestep_fraction: 0.05
  duration: 0.16
  output_interval: 0.0002
