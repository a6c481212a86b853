headline: crossing
spreads: {}
cpu_seconds:
  runs: 552.4099999999999
  calibrations: 410.38
  total: 962.7899999999998
  n_runs: 108
calibrations:
  paper_law_g60:
    number:
      value: 0.41019773824393657
      achieved_decay_time: 0.6922472237685637
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    material:
      value: 0.1352489725190321
      achieved_decay_time: 1.1005131862410291
      target_decay_time: 1.1
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    size:
      value: 0.03125
      achieved_decay_time: 1.8710779635019494
      target_decay_time: 1.5
      converged: false
      bracketed: true
      within_seed_noise: true
      measure: fit
  paper_law_coulomb:
    number:
      value: 0.5560659733895492
      achieved_decay_time: 0.6930125848190325
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    material:
      value: 0.25
      achieved_decay_time: 1.0433036208625523
      target_decay_time: 1.1
      converged: false
      bracketed: true
      within_seed_noise: true
      measure: fit
    size:
      value: 0.2547023649680272
      achieved_decay_time: 1.4427569517031822
      target_decay_time: 1.5
      converged: false
      bracketed: true
      within_seed_noise: false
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
  paper_law_g60:
    material/resin: '(scene): contact.damping_constant 194.321 N s/m^1.25 gives the
      particle-particle contacts of polyacrylic_resin spheres of 4 mm c_n / sqrt(m*
      k_n) = 5.707 (m* = 2.011e-05 kg, k_n = 5.766e+07 N/m^1.5), at or beyond the
      no-rebound limit sqrt(5) = 2.2361 of this law: they would not rebound (restitution
      0), which no engine here takes as a restitution; the largest damping constant
      this fill allows is below 76.14'
  paper_law_g6:
    material/resin: '(scene): contact.damping_constant 194.321 N s/m^1.25 gives the
      particle-particle contacts of polyacrylic_resin spheres of 4 mm c_n / sqrt(m*
      k_n) = 5.707 (m* = 2.011e-05 kg, k_n = 5.766e+07 N/m^1.5), at or beyond the
      no-rebound limit sqrt(5) = 2.2361 of this law: they would not rebound (restitution
      0), which no engine here takes as a restitution; the largest damping constant
      this fill allows is below 76.14'
  paper_law_g600:
    material/resin: '(scene): contact.damping_constant 194.321 N s/m^1.25 gives the
      particle-particle contacts of polyacrylic_resin spheres of 4 mm c_n / sqrt(m*
      k_n) = 5.707 (m* = 2.011e-05 kg, k_n = 5.766e+07 N/m^1.5), at or beyond the
      no-rebound limit sqrt(5) = 2.2361 of this law: they would not rebound (restitution
      0), which no engine here takes as a restitution; the largest damping constant
      this fill allows is below 76.14'
  paper_law_coulomb:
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
  paper_law_g60: 194.3210168485135
  paper_law_g6: 194.3210168485135
  paper_law_g600: 194.3210168485135
  paper_law_coulomb: 194.3210168485135
