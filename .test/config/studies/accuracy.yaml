# A test fixture of the accuracy study (tests/test_workflow.py): the tiny box of tiny.yaml
# with 8 spheres, three time steps and one softened setting, on the reference only.
base: ../../../config/scenes/baseline.yaml
assumptions:
  everything: the tiny box of tiny.yaml, so the accuracy stage runs end to end in seconds
studies:
  timestep:
    title: Time step (tiny)
    variable: time-step fraction
    overrides: &tiny
      particles.count: 8
      container.mass: 0.02
      container.stiffness: 8000.0
      container.damper: 3.0   # decays within the 0.05 s run (about 0.035 s)
      container.excitation.initial_displacement: 0.001
      numerics.duration: 0.05
      numerics.settling_time: 0.02
      numerics.output_interval: 0.0002
    cases:
      f010: {label: "0.1", overrides: {numerics.timestep_fraction: 0.1}}
      f050: {label: "0.5", overrides: {numerics.timestep_fraction: 0.5}}
      paper_dt: {label: "dt = 1e-6 s", overrides: {numerics.timestep_fraction: null, numerics.timestep: 1.0e-6}}
  softening:
    title: Softening (tiny)
    variable: E scale
    overrides: *tiny
    cases:
      E0p01_f050: {label: "E x 0.01, 0.5", overrides: {stiffness_scale: 0.01, numerics.timestep_fraction: 0.5}}
