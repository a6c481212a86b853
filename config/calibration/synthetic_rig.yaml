# A synthetic rig (docs/results/calibration/): two "measured" traces made by the reference
# solver at known values of three unknowns (docs/results/calibration/run.py, the truths
# below), each with 1 % sensor noise; the 30-sphere trace is fitted, the 70-sphere one only
# predicted. The calibration must find the truths inside its 90 % credible intervals and
# the unfitted trace inside its 90 % predictive intervals. SI units.
name: synthetic_rig
description: three unknowns (C, restitution, friction) from one noisy free decay of 30 steel spheres, a 70-sphere decay predicted
assumptions:
  numerics: E x 0.1 and 0.5 of the softened critical step (the hypothesis study's setting), the cheapest whose decay times sit inside the seed spread
  truth: C 0.4 N s/m, restitution 0.7, friction 0.3 (inside the bounds, away from them); packing seeds 1001 and 1002, never a design point's; an unknown the screening drops is held at its prior's centre (restitution 0.725, friction 0.35), not at the truth
  reading_error: the crossing of a noisy envelope read to ~1 % of a time (1 % sensor noise on peaks of the release amplitude's order)
overrides:
  stiffness_scale: 0.1
  numerics.timestep_fraction: 0.5
parameters:
  - key: container.damper
    bounds: [0.2, 1.0]
    nominal: 0.5
    why: the stand-in for rail friction; below 0.2 N s/m a 30-sphere box does not reach 20 % within the run
  - key: [contact.restitution.particle_particle, contact.restitution.particle_wall]
    name: restitution
    bounds: [0.5, 0.95]
    why: hard spheres on each other and on steel below 1 m/s, 0.5-0.9 in the literature
  - key: [contact.friction.particle_particle, contact.friction.particle_wall]
    name: friction
    bounds: [0.1, 0.6]
    why: dry sliding friction of steel on steel
targets:
  traces:
    - name: n30
      scene: ../scenes/baseline.yaml
      measured: ../../docs/results/calibration/rig/n30.csv
      overrides: {particles.count: 30, numerics.duration: 1.8}
      features: [crossing@0.5, crossing@0.2, fit@0.05]
      reading_error: 0.01
    - name: n70
      scene: ../scenes/baseline.yaml
      measured: ../../docs/results/calibration/rig/n70.csv
      overrides: {particles.count: 70, numerics.duration: 1.8}
      features: [crossing@0.5, crossing@0.2, fit@0.05]
      reading_error: 0.01
      predict_only: true
method:
  engine: reference
  seeds: [1, 2]
  screening: {trajectories: 3, levels: 4, threshold: 3.0, seed: 0}
  design: {points: 8, seed: 0}
  refinement: {rounds: 1, points: 3}
  mcmc: {walkers: 32, steps: 3000, burn: 1000, thin: 10, seed: 0}
  level: 0.9
  budget_runs: 120
