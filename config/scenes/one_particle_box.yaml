# An impact damper: one 8 mm steel sphere in a box that is released from 5 mm, no gravity,
# no friction; the sphere only hits the two x walls, so every engine must agree exactly.
name: one_particle_box
description: one 8 mm steel sphere in the free box, no gravity (impact damper)
assumptions:
  container.inner_size: 16 mm along x leaves an 8 mm gap, smaller than twice the amplitude, so impacts happen every cycle
  container.stiffness: 400 N/m as the baseline (10 Hz)
  container.excitation.initial_displacement: 5 mm as the baseline
  contact.restitution: 0.7 as the baseline
container:
  inner_size: [0.016, 0.012, 0.012]
  wall_material: steel_45Mn2
  mass: 0.100
  stiffness: 400.0
  excitation:
    kind: free_decay
    initial_displacement: 0.005
particles:
  material: steel_45Mn2
  diameter: 0.008
  positions: [[0.005, 0.0, 0.006]]  # centred in the box at its initial displacement
contact:
  restitution: {particle_particle: 0.7, particle_wall: 0.7}
effects:
  gravity: false
  friction: false
numerics:
  timestep_fraction: 0.05
  duration: 0.5
  output_interval: 0.0005
