# The forced study's tiny CI version (tests/test_forced_study.py): 12 spheres, soft, one
# frequency, Gamma below the bed's sliding threshold (mu = 0.3) and well above it, 3 cycles.
# Its resonance sweep (below): the force-driven box at 9.5 Hz with and without the fill.
base_scene: ../../../config/scenes/baseline.yaml
description: tiny forced response, 12 spheres, Gamma 0.1 and 2 at 40 Hz
assumptions:
  particles.count: 12 spheres, one loose layer on the floor (fast, not the paper's fill)
  stiffness_scale: E x 0.01, the softest setting the accuracy study measured
engines: [reference, liggghts, yade]
seeds: [1]
overrides:
  stiffness_scale: 0.01
  numerics.timestep_fraction: 0.25
  numerics.settling_time: 0.05
  particles.count: 12
  container: {mass: null, stiffness: null, damper: null,
              excitation: {kind: harmonic, initial_displacement: null, amplitude: 0.001, frequency: 10.0}}
  effects: {damper: false}
frequencies: [40.0]
gamma: [0.1, 2.0]
cycles: 3
rows_per_cycle: 50
# The resonance sweep's tiny version: one frequency near the filled box's resonance, with
# and without the 12 spheres, 6 periods (the steady fit takes the last 3), every engine. The
# empty box's sphere: E 1e9 Pa, 1e7 after the E x 0.01 softening (LIGGGHTS refuses below 5e6).
resonance:
  force: 0.06
  frequencies: [9.5]
  cycles: 6
  rows_per_cycle: 25
  engines: [reference, liggghts, yade]
  seeds: [1]
  overrides:
    container: {mass: 0.100, stiffness: 400.0, damper: 0.25,
                excitation: {kind: force, amplitude: null, frequency: null}}
    effects: {damper: true}
  empty:
    particles: {material: {name: soft_fill, E: 1.0e9, nu: 0.3, density: 1000.0}, diameter: 0.004, count: null}
    effects: {gravity: false, settling: false}
    numerics.settling_time: null
