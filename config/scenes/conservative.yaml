# Conservative check: e = 1, no friction, no damper; total energy must be conserved.
name: conservative
description: 30 steel 4 mm spheres in the free box, elastic and frictionless
container:
  inner_size: [0.040, 0.024, 0.024]
  wall_material: steel_45Mn2
  mass: 0.100
  stiffness: 400.0
  excitation:
    kind: free_decay
    initial_displacement: 0.005
particles:
  material: steel_45Mn2
  diameter: 0.004
  count: 30
  seed: 1
contact:
  restitution: {particle_particle: 1.0, particle_wall: 1.0}
effects:
  gravity: true
  friction: false
numerics:
  timestep_fraction: 0.1
  duration: 0.05
  output_interval: 0.0005
