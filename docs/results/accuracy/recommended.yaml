converged:
- timestep
- f010
targets:
- 0.01
- 0.02
- 0.05
orders:
  liggghts: 0.755991381703633
  reference: 0.6655450962504375
  yade: 0.9705633155015426
runs:
  reference:
    runs: 118
    seeds: 17
    settings: 11
    runs_per_setting:
      softening/E0p01_f020: 14
      softening/E0p01_f050: 13
      softening/E0p1_f020: 12
      softening/E0p1_f050: 9
      timestep/f010: 13
      timestep/f020: 11
      timestep/f030: 8
      timestep/f050: 12
      timestep/f070: 7
      timestep/f090: 12
      timestep/paper_dt: 7
    cpu_hours: 0.2593194444444444
  liggghts:
    runs: 16
    seeds: 3
    settings: 6
    runs_per_setting:
      softening/E0p01_f050: 3
      softening/E0p1_f020: 3
      timestep/f010: 3
      timestep/f020: 2
      timestep/f050: 2
      timestep/f090: 3
    cpu_hours: 0.09962777777777777
fits:
  reference/e_diss_3periods:
    order: 0.6655450962504375
    order_from: the deterministic comparison
    a: -0.0074, 95 % regression t-CI [-0.0113, -0.0034], n = 118
    softening:
      '0.01': +0.0007, 95 % regression t-CI [-0.0014, +0.0028], n = 118
      '0.1': -0.0000, 95 % regression t-CI [-0.0023, +0.0023], n = 118
    runs: 118
    seeds: 17
    residual_sd: 0.004451326749257023
    lack_of_fit_p: 0.4209362892419239
  reference/decay_time:
    order: 0.6655450962504375
    order_from: the deterministic comparison
    a: -0.0294, 95 % regression t-CI [-0.0783, +0.0194], n = 118
    softening:
      '0.01': -0.0143, 95 % regression t-CI [-0.0398, +0.0111], n = 118
      '0.1': +0.0002, 95 % regression t-CI [-0.0280, +0.0285], n = 118
    runs: 118
    seeds: 17
    residual_sd: 0.054735418965864056
    lack_of_fit_p: 0.0697519734133271
  reference/fit_decay_time:
    order: 0.6655450962504375
    order_from: the deterministic comparison
    a: -0.0294, 95 % regression t-CI [-0.0802, +0.0213], n = 118
    softening:
      '0.01': -0.0146, 95 % regression t-CI [-0.0411, +0.0119], n = 118
      '0.1': -0.0002, 95 % regression t-CI [-0.0295, +0.0292], n = 118
    runs: 118
    seeds: 17
    residual_sd: 0.05686086513091273
    lack_of_fit_p: 0.08979560327567083
  reference/active_rate:
    order: 0.6655450962504375
    order_from: the deterministic comparison
    a: +0.0107, 95 % regression t-CI [-0.1007, +0.1221], n = 118
    softening:
      '0.01': -0.0098, 95 % regression t-CI [-0.0679, +0.0482], n = 118
      '0.1': +0.0173, 95 % regression t-CI [-0.0472, +0.0818], n = 118
    runs: 118
    seeds: 17
    residual_sd: 0.12484964536096414
    lack_of_fit_p: 0.8708165034043253
  reference/tail_rate:
    order: 0.6655450962504375
    order_from: the deterministic comparison
    a: +0.0239, 95 % regression t-CI [-0.0528, +0.1006], n = 118
    softening:
      '0.01': +0.0110, 95 % regression t-CI [-0.0290, +0.0510], n = 118
      '0.1': -0.0280, 95 % regression t-CI [-0.0724, +0.0164], n = 118
    runs: 118
    seeds: 17
    residual_sd: 0.08592547952704821
    lack_of_fit_p: 0.43998158851184155
  liggghts/e_diss_3periods:
    order: 0.755991381703633
    order_from: the deterministic comparison
    a: +0.0027, 95 % regression t-CI [-0.0103, +0.0157], n = 16
    softening:
      '0.01': +0.0060, 95 % regression t-CI [-0.0025, +0.0145], n = 16
      '0.1': -0.0052, 95 % regression t-CI [-0.0141, +0.0036], n = 16
    runs: 16
    seeds: 3
    residual_sd: 0.005685129533822988
    lack_of_fit_p: 0.698652657380585
  liggghts/decay_time:
    order: 0.755991381703633
    order_from: the deterministic comparison
    a: +0.0303, 95 % regression t-CI [-0.0569, +0.1174], n = 16
    softening:
      '0.01': -0.0392, 95 % regression t-CI [-0.0960, +0.0176], n = 16
      '0.1': -0.0168, 95 % regression t-CI [-0.0761, +0.0426], n = 16
    runs: 16
    seeds: 3
    residual_sd: 0.03814728727011219
    lack_of_fit_p: 0.8266202495955308
  liggghts/fit_decay_time:
    order: 0.755991381703633
    order_from: the deterministic comparison
    a: +0.0392, 95 % regression t-CI [-0.0538, +0.1323], n = 16
    softening:
      '0.01': -0.0341, 95 % regression t-CI [-0.0947, +0.0265], n = 16
      '0.1': -0.0150, 95 % regression t-CI [-0.0784, +0.0484], n = 16
    runs: 16
    seeds: 3
    residual_sd: 0.04072694323393754
    lack_of_fit_p: 0.8178566070120334
  liggghts/active_rate:
    order: 0.755991381703633
    order_from: the deterministic comparison
    a: +0.0655, 95 % regression t-CI [-0.0102, +0.1413], n = 16
    softening:
      '0.01': +0.0094, 95 % regression t-CI [-0.0399, +0.0587], n = 16
      '0.1': -0.0331, 95 % regression t-CI [-0.0847, +0.0184], n = 16
    runs: 16
    seeds: 3
    residual_sd: 0.03314167967911717
    lack_of_fit_p: 0.617668335951243
  liggghts/tail_rate:
    order: 0.755991381703633
    order_from: the deterministic comparison
    a: -0.0198, 95 % regression t-CI [-0.1318, +0.0922], n = 16
    softening:
      '0.01': +0.0172, 95 % regression t-CI [-0.0557, +0.0902], n = 16
      '0.1': -0.0156, 95 % regression t-CI [-0.0919, +0.0607], n = 16
    runs: 16
    seeds: 3
    residual_sd: 0.049033476643907205
    lack_of_fit_p: 0.3535595041082786
recommended:
  reference:
    e_diss_3periods:
    - target: 0.05
      setting: softening/E0p01_f050
      fraction: 0.5
      stiffness_scale: 0.01
      seconds: 2.1
      error: -0.0023608919762682667
      interval: -0.24%, 95 % regression t-CI [-0.51, +0.04], n = 118
      bound: 0.004671961783666002
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: softening/E0p01_f050
      fraction: 0.5
      stiffness_scale: 0.01
      seconds: 2.1
      error: -0.0023608919762682667
      interval: -0.24%, 95 % regression t-CI [-0.51, +0.04], n = 118
      bound: 0.004671961783666002
      resolved: true
      converged: false
      price: 1.0
      cheapest_within: .nan
    - target: 0.01
      setting: softening/E0p01_f050
      fraction: 0.5
      stiffness_scale: 0.01
      seconds: 2.1
      error: -0.0023608919762682667
      interval: -0.24%, 95 % regression t-CI [-0.51, +0.04], n = 118
      bound: 0.004671961783666002
      resolved: true
      converged: false
      price: 1.0
      cheapest_within: .nan
    decay_time:
    - target: 0.05
      setting: softening/E0p01_f020
      fraction: 0.2
      stiffness_scale: 0.01
      seconds: 2.33
      error: -0.018049851278148822
      interval: -1.80%, 95 % regression t-CI [-4.48, +0.87], n = 118
      bound: 0.04043720325433067
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: timestep/paper_dt
      fraction: 0.33384574343428636
      stiffness_scale: 1.0
      seconds: 6.96
      error: -0.007827828319100762
      interval: -0.78%, 95 % regression t-CI [-2.08, +0.52], n = 118
      bound: 0.018694360072901012
      resolved: true
      converged: false
      price: 2.9871244635193133
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 13.23
      error: -0.003728265315490177
      interval: -0.37%, 95 % regression t-CI [-0.99, +0.25], n = 118
      bound: 0.008903814878644133
      resolved: true
      converged: false
      price: 1.9008620689655173
      cheapest_within: .nan
    fit_decay_time:
    - target: 0.05
      setting: softening/E0p01_f020
      fraction: 0.2
      stiffness_scale: 0.01
      seconds: 2.33
      error: -0.018329040601114725
      interval: -1.83%, 95 % regression t-CI [-4.61, +0.95], n = 118
      bound: 0.04158572202251459
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: timestep/paper_dt
      fraction: 0.33384574343428636
      stiffness_scale: 1.0
      seconds: 6.96
      error: -0.00782348321150441
      interval: -0.78%, 95 % regression t-CI [-2.13, +0.57], n = 118
      bound: 0.019111976259834962
      resolved: true
      converged: false
      price: 2.9871244635193133
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 13.23
      error: -0.0037261958125216436
      interval: -0.37%, 95 % regression t-CI [-1.02, +0.27], n = 118
      bound: 0.009102718569612148
      resolved: true
      converged: false
      price: 1.9008620689655173
      cheapest_within: .nan
    active_rate:
    - target: 0.05
      setting: timestep/f050
      fraction: 0.5
      stiffness_scale: 1.0
      seconds: 6.074999999999999
      error: 0.004438589911565981
      interval: +0.44%, 95 % regression t-CI [-4.17, +5.06], n = 118
      bound: 0.04308158195054273
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 13.23
      error: 0.0013559685431383326
      interval: +0.14%, 95 % regression t-CI [-1.28, +1.55], n = 118
      bound: 0.013161222612918046
      resolved: true
      converged: false
      price: 2.177777777777778
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f010
      fraction: 0.1
      stiffness_scale: 1.0
      seconds: 22.07
      error: 0.0
      interval: +0.00%, 95 % regression t-CI [+0.00, +0.00], n = 118
      bound: 0.0
      resolved: true
      converged: true
      price: 1.6681783824640968
      cheapest_within:
        setting: softening/E0p01_f050
        seconds: 2.1
        interval: -0.54%, 95 % regression t-CI [-8.29, +7.21], n = 118
        bound: 0.0702299739212117
        seeds_to_resolve: 3011
    tail_rate:
    - target: 0.05
      setting: softening/E0p01_f020
      fraction: 0.2
      stiffness_scale: 0.01
      seconds: 2.33
      error: 0.014024534610245783
      interval: +1.40%, 95 % regression t-CI [-2.80, +5.60], n = 118
      bound: 0.04916894366453517
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 13.23
      error: 0.003023699434592581
      interval: +0.30%, 95 % regression t-CI [-0.67, +1.27], n = 118
      bound: 0.011148449120118049
      resolved: true
      converged: false
      price: 5.6781115879828326
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f010
      fraction: 0.1
      stiffness_scale: 1.0
      seconds: 22.07
      error: 0.0
      interval: +0.00%, 95 % regression t-CI [+0.00, +0.00], n = 118
      bound: 0.0
      resolved: true
      converged: true
      price: 1.6681783824640968
      cheapest_within:
        setting: timestep/f050
        seconds: 6.074999999999999
        interval: +0.99%, 95 % regression t-CI [-2.19, +4.17], n = 118
        bound: 0.036493024889526826
        seeds_to_resolve: 100001
  liggghts:
    e_diss_3periods:
    - target: 0.05
      setting: softening/E0p01_f050
      fraction: 0.5
      stiffness_scale: 0.01
      seconds: 2.51
      error: 0.0071336726529746125
      interval: +0.71%, 95 % regression t-CI [-0.23, +1.66], n = 16
      bound: 0.014830193194984471
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: softening/E0p01_f050
      fraction: 0.5
      stiffness_scale: 0.01
      seconds: 2.51
      error: 0.0071336726529746125
      interval: +0.71%, 95 % regression t-CI [-0.23, +1.66], n = 16
      bound: 0.014830193194984471
      resolved: true
      converged: false
      price: 1.0
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f090
      fraction: 0.9000000000000001
      stiffness_scale: 1.0
      seconds: 7.41
      error: 0.0020185229230882695
      interval: +0.20%, 95 % regression t-CI [-0.77, +1.17], n = 16
      bound: 0.009922084245873678
      resolved: true
      converged: false
      price: 2.9521912350597614
      cheapest_within: .nan
    decay_time:
    - target: 0.05
      setting: timestep/f050
      fraction: 0.5
      stiffness_scale: 1.0
      seconds: 11.085
      error: 0.01261321534644765
      interval: +1.26%, 95 % regression t-CI [-2.37, +4.89], n = 16
      bound: 0.042158684274068256
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 31.695
      error: 0.0036563603985565623
      interval: +0.37%, 95 % regression t-CI [-0.69, +1.42], n = 16
      bound: 0.01222109822126886
      resolved: true
      converged: false
      price: 2.8592692828146142
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f010
      fraction: 0.1
      stiffness_scale: 1.0
      seconds: 69.31
      error: 0.0
      interval: +0.00%, 95 % regression t-CI [+0.00, +0.00], n = 16
      bound: 0.0
      resolved: true
      converged: true
      price: 2.1867802492506705
      cheapest_within:
        setting: timestep/f020
        seconds: 31.695
        interval: +0.37%, 95 % regression t-CI [-0.69, +1.42], n = 16
        bound: 0.01222109822126886
        seeds_to_resolve: 4
    fit_decay_time:
    - target: 0.05
      setting: timestep/f050
      fraction: 0.5
      stiffness_scale: 1.0
      seconds: 11.085
      error: 0.016344683429863248
      interval: +1.63%, 95 % regression t-CI [-2.24, +5.51], n = 16
      bound: 0.047888122608513155
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 31.695
      error: 0.004738050653890313
      interval: +0.47%, 95 % regression t-CI [-0.65, +1.60], n = 16
      bound: 0.01388196667206687
      resolved: true
      converged: false
      price: 2.8592692828146142
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f010
      fraction: 0.1
      stiffness_scale: 1.0
      seconds: 69.31
      error: 0.0
      interval: +0.00%, 95 % regression t-CI [+0.00, +0.00], n = 16
      bound: 0.0
      resolved: true
      converged: true
      price: 2.1867802492506705
      cheapest_within:
        setting: timestep/f020
        seconds: 31.695
        interval: +0.47%, 95 % regression t-CI [-0.65, +1.60], n = 16
        bound: 0.01388196667206687
        seeds_to_resolve: 5
    active_rate:
    - target: 0.05
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 31.695
      error: 0.007918383784066292
      interval: +0.79%, 95 % regression t-CI [-0.12, +1.71], n = 16
      bound: 0.015359274546391674
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 31.695
      error: 0.007918383784066292
      interval: +0.79%, 95 % regression t-CI [-0.12, +1.71], n = 16
      bound: 0.015359274546391674
      resolved: true
      converged: false
      price: 1.0
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f010
      fraction: 0.1
      stiffness_scale: 1.0
      seconds: 69.31
      error: 0.0
      interval: +0.00%, 95 % regression t-CI [+0.00, +0.00], n = 16
      bound: 0.0
      resolved: true
      converged: true
      price: 2.1867802492506705
      cheapest_within:
        setting: timestep/f020
        seconds: 31.695
        interval: +0.79%, 95 % regression t-CI [-0.12, +1.71], n = 16
        bound: 0.015359274546391674
        seeds_to_resolve: 15
    tail_rate:
    - target: 0.05
      setting: timestep/f050
      fraction: 0.5
      stiffness_scale: 1.0
      seconds: 11.085
      error: -0.008255877938595104
      interval: -0.83%, 95 % regression t-CI [-5.49, +3.84], n = 16
      bound: 0.046232813240383086
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 31.695
      error: -0.002393241082536306
      interval: -0.24%, 95 % regression t-CI [-1.59, +1.11], n = 16
      bound: 0.013402120141681972
      resolved: true
      converged: false
      price: 2.8592692828146142
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f010
      fraction: 0.1
      stiffness_scale: 1.0
      seconds: 69.31
      error: 0.0
      interval: +0.00%, 95 % regression t-CI [+0.00, +0.00], n = 16
      bound: 0.0
      resolved: true
      converged: true
      price: 2.1867802492506705
      cheapest_within:
        setting: softening/E0p01_f050
        seconds: 2.51
        interval: +0.90%, 95 % regression t-CI [-7.26, +9.06], n = 16
        bound: 0.0753657571721492
        seeds_to_resolve: 4068
all_engines:
  '0.01':
    setting: timestep/f010
    seconds_all_engines: 91.38
  '0.02':
    setting: timestep/f020
    seconds_all_engines: 44.925
  '0.05':
    setting: timestep/f050
    seconds_all_engines: 17.16
