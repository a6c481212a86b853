headline: crossing
spreads:
  number:
    crossing: 0.020866400945519507
    fit: 0.02832895144582808
    knee: 0.08830516271562627
    ratio_fit_to_crossing: 1.3576347698768318
  material:
    crossing: 0.08538248223739252
    fit: 0.08548387775442826
    knee: 0.06268583393031824
    ratio_fit_to_crossing: 1.0011875447325813
  size:
    crossing: 0.07071006960602548
    fit: 0.06758115167288019
    knee: 0.08196998276126617
    ratio_fit_to_crossing: 0.9557500374334427
cpu_seconds:
  runs: 4554.740000000003
  calibrations: 1841.5300000000002
  total: 6396.270000000004
  n_runs: 522
calibrations:
  today:
    number:
      value: 0.562849830258076
      achieved_decay_time: 0.6864457478621253
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    material:
      value: 0.22055117110181577
      achieved_decay_time: 1.1262264060577238
      target_decay_time: 1.1
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    size:
      value: 0.25
      achieved_decay_time: 1.5168483191804627
      target_decay_time: 1.5
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
  cn05:
    number:
      value: 0.5
      achieved_decay_time: 0.6871553212942796
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    material:
      value: 0.25
      achieved_decay_time: 1.1599565739289868
      target_decay_time: 1.1
      converged: false
      bracketed: true
      within_seed_noise: true
      measure: fit
    size:
      value: 0.289576110338854
      achieved_decay_time: 1.501898729237797
      target_decay_time: 1.5
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
  cn07:
    number:
      value: 0.5549512565438562
      achieved_decay_time: 0.6796384085364678
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: false
      measure: fit
    material:
      value: 0.2392705206240047
      achieved_decay_time: 1.132787311489173
      target_decay_time: 1.1
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    size:
      value: 0.2239330289330963
      achieved_decay_time: 1.5009557411286352
      target_decay_time: 1.5
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
  cn09:
    number:
      value: 0.5451197738174698
      achieved_decay_time: 0.6975321414076738
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    material:
      value: 0.21020025836400524
      achieved_decay_time: 1.1851835361860477
      target_decay_time: 1.1
      converged: false
      bracketed: true
      within_seed_noise: false
      measure: fit
    size:
      value: 0.2909901549273704
      achieved_decay_time: 1.535154061226796
      target_decay_time: 1.5
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
  literature:
    material:
      value: 0.25008376604830806
      achieved_decay_time: 1.1430856954259254
      target_decay_time: 1.1
      converged: false
      bracketed: true
      within_seed_noise: false
      measure: fit
  size_box:
    size:
      value: 0.2341850850772254
      achieved_decay_time: 1.3941412666204853
      target_decay_time: 1.5
      converged: false
      bracketed: true
      within_seed_noise: false
      measure: fit
  rolling_low:
    number:
      value: 0.596426161080581
      achieved_decay_time: 0.6913619885764986
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    material:
      value: 0.24154363363860842
      achieved_decay_time: 1.1332669821032184
      target_decay_time: 1.1
      converged: false
      bracketed: true
      within_seed_noise: true
      measure: fit
    size:
      value: 0.2997730376901734
      achieved_decay_time: 1.4551210886948696
      target_decay_time: 1.5
      converged: true
      bracketed: true
      within_seed_noise: false
      measure: fit
  rolling_high:
    number:
      value: 0.5833757296232468
      achieved_decay_time: 0.7157020229554383
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    material:
      value: 0.3002400245820196
      achieved_decay_time: 1.1076450463743992
      target_decay_time: 1.1
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
    size:
      value: 0.28472676185885504
      achieved_decay_time: 1.5194214768690995
      target_decay_time: 1.5
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: fit
  knee:
    number:
      value: 0.4663709973721213
      achieved_decay_time: 0.6822440178739526
      target_decay_time: 0.7
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: knee
    material:
      value: 0.10473526769318914
      achieved_decay_time: 1.114937368865252
      target_decay_time: 1.1
      converged: true
      bracketed: true
      within_seed_noise: true
      measure: knee
    size:
      value: 0.0
      achieved_decay_time: 0.39370214207152165
      target_decay_time: 1.5
      converged: false
      bracketed: false
      within_seed_noise: false
      measure: knee
  cn07_box:
    size:
      value: 0.20915373684101618
      achieved_decay_time: 1.5173097902132207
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
