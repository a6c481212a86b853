calibrations:
  global_viscous:
    material:
      value: 0.25382353608649044
      achieved_decay_time: 1.1203107263938865
      target_decay_time: 1.1
      converged: true
      bracketed: true
      within_seed_noise: true
    number:
      value: 0.5802957668615152
      achieved_decay_time: 0.7065963173554191
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
  global_local:
    material:
      value: 0.5311480886236206
      achieved_decay_time: 1.0827477824814675
      target_decay_time: 1.1
      converged: true
      bracketed: true
      within_seed_noise: true
    number:
      value: 0.8856102478111532
      achieved_decay_time: 0.7018724647868514
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
    size:
      value: 0.5
      achieved_decay_time: 1.539598332362612
      target_decay_time: 1.5
      converged: true
      bracketed: true
      within_seed_noise: true
runs:
  global_viscous: 42
  global_local: 44
