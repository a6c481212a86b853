headline: crossing
spreads:
  number:
    crossing: 0.018877207789890386
    fit: 0.022437671629966738
    knee: 0.10547575528817253
    ratio_fit_to_crossing: 1.1886117840999315
  material:
    crossing: 0.12190414269962083
    fit: 0.12328217702974226
    knee: 0.08471962723289839
    ratio_fit_to_crossing: 1.011304245283255
  size:
    crossing: 0.18802605329725774
    fit: 0.1865173533455229
    knee: 0.10479046997487665
    ratio_fit_to_crossing: 0.9919761122180782
cpu_seconds:
  runs: 2607.9999999999977
  calibrations: 1360.8100000000002
  total: 3968.8099999999977
  n_runs: 156
calibrations:
  today:
    number:
      value: 0.5645290223007313
      achieved_decay_time: 0.699175436564425
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    material:
      value: 0.17800723427275836
      achieved_decay_time: 1.0617321249723792
      target_decay_time: 1.1
      converged: false
      bracketed: true
      within_seed_noise: true
      measure: fit
    size:
      value: 0.2481535584302853
      achieved_decay_time: 1.5107992978982545
      target_decay_time: 1.5
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
  cn07:
    number:
      value: 0.5643497921025573
      achieved_decay_time: 0.7091580073338841
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    material:
      value: 0.2252612292823856
      achieved_decay_time: 1.1042532040007609
      target_decay_time: 1.1
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    size:
      value: 0.24437845063057465
      achieved_decay_time: 1.5546764403592408
      target_decay_time: 1.5
      converged: false
      bracketed: true
      within_seed_noise: false
      measure: fit
  literature:
    material:
      value: 0.25
      achieved_decay_time: 1.1204405101925157
      target_decay_time: 1.1
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
  size_box:
    size:
      value: 0.25
      achieved_decay_time: 1.483028369765834
      target_decay_time: 1.5
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
refused:
  cn05:
    material/resin: '(scene): contact.damping_constant 371.135 N s/m^1.25 gives the
      particle-particle contacts of polyacrylic_resin spheres of 4 mm c_n / sqrt(m*
      k_n) = 10.9 (m* = 2.011e-05 kg, k_n = 5.766e+07 N/m^1.5), at or beyond the no-rebound
      limit sqrt(5) = 2.2361 of this law: they would not rebound (restitution 0),
      which no engine here takes as a restitution; the largest damping constant this
      fill allows is below 76.14'
  cn07:
    material/resin: '(scene): contact.damping_constant 194.321 N s/m^1.25 gives the
      particle-particle contacts of polyacrylic_resin spheres of 4 mm c_n / sqrt(m*
      k_n) = 5.707 (m* = 2.011e-05 kg, k_n = 5.766e+07 N/m^1.5), at or beyond the
      no-rebound limit sqrt(5) = 2.2361 of this law: they would not rebound (restitution
      0), which no engine here takes as a restitution; the largest damping constant
      this fill allows is below 76.14'
damping_constants:
  cn05: 371.135263818501
  cn07: 194.3210168485135
  cn09: 57.73804243701737
  cn07_box: 194.3210168485135
