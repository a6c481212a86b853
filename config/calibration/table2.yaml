# Table 2 of the paper (YANG, ZHAO, HE 2017; docs/paper.md) calibrated jointly over its three
# studies (damper_analysis.studies.joint_calibration; schema
# workflow/schemas/calibration.schema.json): the box damper C per study (the studies cannot
# share one set of conditions, config/studies/paper.yaml), the contact unknowns shared.
# The measured column (the paper's rig) is calibrated; the simulated column (the paper's DEM)
# is a second column of the same runs (add it to targets.table.columns), left out on
# 2026-12-25 for compute. SI units.
name: table2
description: Table 2's decay times, C per study and the shared restitution and friction, on the reference solver
assumptions:
  numerics: the hypothesis study's setting (config/studies/hypotheses.yaml), E x 0.1 and 0.5 of the softened critical step, whose decay-time error on the reference, +2.4 % (95 % paired t-CI [-27.7, +32.5], n = 3; config/studies/hypotheses.yaml), is not resolved from the seed spread
  measure: the two-regime fit's time to 5 % (as the hypothesis study), which exists for a run cut before its tail reaches 5 %, so every trial runs only 1.6 x the case's paper time
  reading_error: Table 2 prints 0.1 s steps; a printed value is the true one rounded, uniform within +-0.05 s, sd 0.029 s
  gamma_s: the paper's eq. 4 law at gamma_s = 60 N s m^-3/2 for every contact, whose slip decay rate on a 4 mm steel sphere resting on the floor is about the box's omega (config/studies/hypotheses.yaml); not calibrated, to keep the runs within the budget
  restitution and friction: one value for every contact (pp and pw), as the base scene assumes; bounds from the literature ranges the base scene cites
overrides:
  stiffness_scale: 0.1
  numerics.timestep_fraction: 0.5
# The model choices, each calibrated on its own runs: today's Hertz-Mindlin law and the
# paper's eq. 4 tangential law (viscous friction capped by Coulomb, no spring; its gamma_s
# at the middle of the hypothesis study's scan, config/studies/hypotheses.yaml paper_law_g60).
models:
  mindlin: {}
  paper_law: {contact.tangential: viscous_coulomb, contact.tangential_damping: {particle_particle: 60.0, particle_wall: 60.0}}
parameters:
  - key: container.damper
    per: study
    bounds: [0.0, 1.0]
    nominal: 0.06
    why: the stand-in for rail friction the paper adds as C and never states; 1 N s/m is a 7.9 % damping ratio, the box alone decaying in 0.6 s
  - key: [contact.restitution.particle_particle, contact.restitution.particle_wall]
    name: restitution
    bounds: [0.5, 0.95]
    nominal: 0.7
    why: hard spheres on each other and on steel at impact speeds below 1 m/s, 0.5-0.9 in the literature
  - key: [contact.friction.particle_particle, contact.friction.particle_wall]
    name: friction
    bounds: [0.1, 0.6]
    nominal: 0.3
    why: dry sliding friction of steel, ceramic, lead and resin on each other and on steel
targets:
  table:
    file: ../studies/paper.yaml
    columns: [measured]
    measure: fit
    threshold: 0.05
    reading_error: 0.029
    duration_factor: 1.6
method:
  engine: reference
  seeds: [1, 2]
  design: {points: 10, seed: 0}
  refinement: {rounds: 0, points: 2}
  mcmc: {walkers: 24, steps: 2500, burn: 700, thin: 6, seed: 0}
  level: 0.9
  budget_runs: 400
