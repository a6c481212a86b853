# Verification of the force-driven box (docs/results/forced/): the box of 0.1 kg on its spring
# (k = 400 N/m) and damper C, pushed by F(t) = F0 sin(2 pi f t) from rest, with its fill
# absent: one sphere floats at the centre without gravity and is never reached by a wall
# (the box's largest excursion, 2 x the steady 3 mm, is well inside the 18 mm gap), so the
# box is the textbook driven oscillator, whose steady amplitude and lag are
# X = F0 / sqrt((k - M w^2)^2 + (C w)^2), phi = atan2(C w, k - M w^2). SI units.
name: driven_box
description: a force-driven box on its spring and damper, its fill absent (closed-form steady response)
assumptions:
  container.damper: 2.53 N s/m, damping ratio 0.2, so the start transient exp(-zeta omega_n t) falls e-fold in 0.08 s
  container.excitation.amplitude: 0.5 N, a steady amplitude of 3 mm at 9 Hz, the baseline's free-decay amplitude scale
  container.excitation.frequency: 9 Hz, just below the box's 10.07 Hz natural frequency, where M, k and C all matter
  particles: one 4 mm sphere of a soft made-up material (E 1e7 Pa), never touched; only its time step matters
  numerics.duration: 0.8 s, 7.2 periods; the test fits the last 3 whole periods (from 0.44 s, 5.6 e-folds of the transient)
container:
  inner_size: [0.040, 0.024, 0.024]
  wall_material: steel_45Mn2
  mass: 0.100
  stiffness: 400.0
  damper: 2.53
  excitation:
    kind: force
    amplitude: 0.5
    frequency: 9.0
particles:
  material: {name: soft_fill, E: 1.0e7, nu: 0.3, density: 1000.0}
  diameter: 0.004
  positions: [[0.0, 0.0, 0.012]]  # the centre; gravity is off
contact:
  restitution: {particle_particle: 0.7, particle_wall: 0.7}
  friction: {particle_particle: 0.3, particle_wall: 0.3}
effects:
  gravity: false
  friction: true
  damper: true
numerics:
  timestep_fraction: 0.2
  duration: 0.8
  output_interval: 0.001
