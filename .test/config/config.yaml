# The tiny end-to-end configuration of CI (tests/test_workflow.py): every stage of the
# pipeline on every landed engine, in a few minutes on 2 cores. Not physics: a stiff,
# light box (100 Hz) with a few spheres, so a 0.05 s run holds 5 periods and decays.
#   snakemake --directory .test --cores 2        (or the test, in a temporary directory)
studies:
  - .test/config/studies/tiny.yaml
engines: [reference, liggghts, yade]
skip_unavailable_engines: true
seeds: [1, 2]
overrides:
  numerics.timestep_fraction: 0.25
engine_options:
  liggghts: {mpi: 1}
  yade: {threads: 1}
metrics:
  threshold: null
calibration:
  enabled: true
  engine: reference
  parameter: container.damper
  bracket: [0.0, 8.0]
  seeds: [1]
  tolerance: 0.05
  max_evaluations: 8  # 6 left the material fit 5.6 % off the target (C = 0 never decays: two bisections); it converges in 7
crosscheck:
  reference: reference
  margins:  # the default config's (config/config.yaml says why)
    e_diss_3periods: {relative: 0.015, why: the default config's}
    decay_time: {relative: 0.05, why: the default config's}
verification:
  enabled: true
  scene: config/scenes/single_drop.yaml
  restitution: [0.7]
  tolerance: 0.02
accuracy:
  enabled: true
  study: .test/config/studies/accuracy.yaml
  converged: timestep/f010
  paper_case: timestep/paper_dt
  default_case: softening/E0p01_f050
  engines: [reference]
  seeds: [1, 2]
  targets: [0.01, 0.05]
  deterministic:
    seeds: [1]
    duration: 0.01
    output_interval: 0.0002
    parting: 1.0e-3
    times: [0.002]
    finer: {reference: [0.025, 0.05]}
hypotheses:
  study: .test/config/studies/hypotheses.yaml
# Forced response (target `forced`, docs/results/forced/; not part of `rule all`): the fill's effective
# mass and damping and loss factor versus Gamma = A omega^2 / g at two frequencies.
forced:
  study: .test/config/studies/forced.yaml
