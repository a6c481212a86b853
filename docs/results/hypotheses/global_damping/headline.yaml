calibrations:
  global_viscous:
    number:
      value: 0.5802957668615152
      achieved_decay_time: 0.7065963173554191
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
  global_local:
    number:
      value: 0.8856102478111532
      achieved_decay_time: 0.7018724647868514
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
runs:
  global_viscous: 8
  global_local: 11
