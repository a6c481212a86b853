calibrations:
  paper_law_coulomb:
    material:
      value: 0.25
      achieved_decay_time: 1.0433036208625523
      target_decay_time: 1.1
      converged: false
      bracketed: true
      within_seed_noise: true
    number:
      value: 0.5560659733895492
      achieved_decay_time: 0.6930125848190325
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
    size:
      value: 0.2547023649680272
      achieved_decay_time: 1.4427569517031822
      target_decay_time: 1.5
      converged: false
      bracketed: true
      within_seed_noise: false
runs:
  paper_law_coulomb: 108
