calibrations:
  amp_1mm:
    material:
      value: 0.5395158198370696
      achieved_decay_time: 1.0711699493619062
      target_decay_time: 1.1
      converged: true
      bracketed: true
      within_seed_noise: true
    number:
      value: 0.8766466636507746
      achieved_decay_time: 0.6928530104542197
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
    size:
      value: 0.5
      achieved_decay_time: 1.4951143131820226
      target_decay_time: 1.5
      converged: true
      bracketed: true
      within_seed_noise: true
runs:
  amp_1mm: 60
