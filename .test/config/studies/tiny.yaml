# A test fixture, not a comparison: two studies of two cases each on a stiff, light box
# (M = 20 g, k = 8000 N/m, 100 Hz, released from 1 mm) so that 0.05 s holds five periods.
# The `paper:` values are the paper's Table 2 decay times divided by 30, only so that the
# calibration, trend and Table 2 code paths run; they mean nothing for this box.
base: ../../../config/scenes/baseline.yaml
assumptions:
  container: 20 g box on 8000 N/m (100 Hz) from 1 mm, a tiny stand-in of the baseline so CI runs in minutes
  numerics: 0.05 s after a 0.02 s settling, output every 0.2 ms (25 samples per half period)
studies:
  number:
    title: Number of particles (tiny)
    variable: number of steel 4 mm spheres
    fit: n12
    overrides: &tiny
      container.mass: 0.02
      container.stiffness: 8000.0
      container.damper: 0.5
      container.excitation.initial_displacement: 0.001
      numerics.duration: 0.05
      numerics.settling_time: 0.02
      numerics.output_interval: 0.0002
    cases:
      n6:
        label: "6"
        overrides: {particles.count: 6}
        paper: {simulated: 0.030, measured: 0.0267}
      n12:
        label: "12"
        overrides: {particles.count: 12}
        paper: {simulated: 0.0233, measured: 0.020}
  material:
    title: Particle material (tiny)
    variable: material of 8 spheres of 4 mm
    fit: steel
    overrides:
      <<: *tiny
      particles.count: 8
    cases:
      steel:
        label: 45Mn2
        overrides: {particles.material: steel_45Mn2}
        paper: {simulated: 0.0367, measured: 0.0333}
      resin:
        label: polyacrylic resin
        overrides: {particles.material: polyacrylic_resin}
        paper: {simulated: 0.0733, measured: 0.0667}
