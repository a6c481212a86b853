# What accuracy costs in time (docs/results/accuracy/): the baseline damper over time steps and contact softening,
# on every engine and many packing seeds (config/config.yaml `accuracy`). Each setting's
# error is measured against the engine's converged value (its finest setting,
# `timestep/f010`), from one regression of all the engine's runs
# (studies/accuracy_pooled.py); labels read "E x <stiffness scale>, <step / critical step>".
# SI units.
base: ../scenes/baseline.yaml

assumptions:
  container.damper: 0.59 N s/m, the number study's fitted C (results/calibration/number.yaml), so that the baseline decays in about 0.7 s as the paper's 70 spheres do (with the base scene's 0.06 it does not decay within a run)
  numerics.duration: 1.0 s, about 1.5 x that decay time, so every setting's decay time lies inside the run
  converged value: the finest setting (0.1 of the critical step, stiff materials); its own error against a quarter of its step is in docs/results/accuracy/README.md (the deterministic comparison)

studies:
  timestep:
    title: Time step (stiff materials, E as in Table 1)
    variable: time step as a fraction of the critical step (eq. 8, tangential mode)
    overrides:
      container.damper: 0.59
      numerics.duration: 1.0
    cases:
      f010: {label: "E x 1, 0.1", overrides: {numerics.timestep_fraction: 0.1}}
      f020: {label: "E x 1, 0.2", overrides: {numerics.timestep_fraction: 0.2}}
      f030: {label: "E x 1, 0.3", overrides: {numerics.timestep_fraction: 0.3}}
      f050: {label: "E x 1, 0.5", overrides: {numerics.timestep_fraction: 0.5}}
      f070: {label: "E x 1, 0.7", overrides: {numerics.timestep_fraction: 0.7}}
      f090: {label: "E x 1, 0.9", overrides: {numerics.timestep_fraction: 0.9}}
      paper_dt:
        label: "E x 1, paper dt 1e-6 s"
        # the paper's own step (section 3), 0.33 of this scene's critical step
        overrides: {numerics.timestep_fraction: null, numerics.timestep: 1.0e-6}

  softening:
    title: Contact softening (E scaled, step scaled with it)
    variable: Young's modulus scale x time-step fraction
    overrides:
      container.damper: 0.59
      numerics.duration: 1.0
    cases:
      E0p1_f020: {label: "E x 0.1, 0.2", overrides: {stiffness_scale: 0.1, numerics.timestep_fraction: 0.2}}
      E0p1_f050: {label: "E x 0.1, 0.5", overrides: {stiffness_scale: 0.1, numerics.timestep_fraction: 0.5}}
      E0p01_f020: {label: "E x 0.01, 0.2", overrides: {stiffness_scale: 0.01, numerics.timestep_fraction: 0.2}}
      E0p01_f050: {label: "E x 0.01, 0.5", overrides: {stiffness_scale: 0.01, numerics.timestep_fraction: 0.5}}
