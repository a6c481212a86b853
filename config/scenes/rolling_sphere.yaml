# Verification of the force column (docs/results/forced/): one 8 mm steel sphere resting on the floor of
# a box shaken horizontally, X = A sin(2 pi f t). While it rolls without slipping its force
# on the box is -(2/7) m X'' (effective mass 2m/7, nothing dissipated); it rolls as long as
# the friction it needs, (2/7) m |X''|, is below mu m g, i.e. |X''| < 3.5 mu g, and slips
# above, where the force it puts on the box is capped at mu m g. SI units.
name: rolling_sphere
description: one 8 mm steel sphere on the floor of a horizontally shaken box (rolling and slipping)
assumptions:
  container.inner_size: 40 mm along x, so the sphere's drift after the release slip (a few mm) never reaches a side wall
  container.excitation.frequency: 40 Hz, a typical shaker test frequency, far below the contact's rocking frequency (kHz)
  container.excitation.amplitude: 0.147 mm, a peak acceleration 0.9 x 3.5 mu g (rolling); tests set 0.98 x and 1.02 x
  contact.friction: 0.3 dry steel on steel sliding friction, as the baseline
  contact.restitution: 0.7 as the baseline (only the settling's normal vibration feels it)
  numerics.timestep_fraction: 0.2 of the critical step, the usual Rayleigh fraction; a single contact at rest
  numerics.settling_time: 0.01 s, hundreds of normal contact periods to settle the sphere onto its static overlap
container:
  inner_size: [0.040, 0.012, 0.012]
  wall_material: steel_45Mn2
  excitation:
    kind: harmonic
    amplitude: 0.00014676
    frequency: 40.0
particles:
  material: steel_45Mn2
  diameter: 0.008
  positions: [[0.0, 0.0, 0.004]]  # touching the floor
contact:
  restitution: {particle_particle: 0.7, particle_wall: 0.7}
  friction: {particle_particle: 0.3, particle_wall: 0.3}
effects:
  gravity: true
  friction: true
  settling: true
numerics:
  timestep_fraction: 0.2
  duration: 0.0776   # 3 cycles and 10 rows: the fit takes the last 2 whole cycles
  output_interval: 0.00025
  settling_time: 0.01
