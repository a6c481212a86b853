# The paper's base case: 70 steel (45Mn2) spheres of 4 mm in a box of 0.100 kg on a spring,
# released from an initial displacement (free decay). SI units.
name: baseline
description: 70 steel 4 mm spheres, free decay of a 0.1 kg box (paper section 3)
assumptions:  # every number the paper does not give, and why it is plausible
  container.inner_size: 40 x 24 x 24 mm, a small lab damper cavity; fill 10 %, about the paper's pictured fill
  container.wall_material: steel walls, as a machined damper housing would be
  container.stiffness: 400 N/m, box-alone natural frequency 10 Hz, typical of particle-damper test rigs
  container.damper: 0.06 N s/m, 0.5 % damping ratio, a stand-in for rail friction (the paper adds C for it)
  container.excitation.initial_displacement: 5 mm, peak box acceleration about 2 g, enough to throw the bed
  contact.restitution: 0.7 steel on steel at impact speeds below 1 m/s (measured 0.6-0.9 in the literature)
  contact.friction: 0.3 dry steel on steel sliding friction
  numerics.settling_time: 0.15 s, longer than the fall through the box (0.07 s) plus a few bounces
container:
  inner_size: [0.040, 0.024, 0.024]
  wall_material: steel_45Mn2
  mass: 0.100
  stiffness: 400.0
  damper: 0.06
  excitation:
    kind: free_decay
    initial_displacement: 0.005
particles:
  material: steel_45Mn2
  diameter: 0.004
  count: 70
  seed: 1
contact:
  restitution: {particle_particle: 0.7, particle_wall: 0.7}
  friction: {particle_particle: 0.3, particle_wall: 0.3}
effects:
  gravity: true
  friction: true
  damper: true
  settling: true
numerics:
  timestep_fraction: 0.1
  duration: 1.5
  output_interval: 0.001
  settling_time: 0.15
