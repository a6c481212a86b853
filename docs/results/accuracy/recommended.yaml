converged:
- timestep
- f010
targets:
- 0.01
- 0.02
- 0.05
orders:
  reference: 0.6655450962504375
runs:
  reference:
    runs: 81
    seeds: 12
    settings: 11
    runs_per_setting:
      softening/E0p01_f020: 10
      softening/E0p01_f050: 9
      softening/E0p1_f020: 8
      softening/E0p1_f050: 7
      timestep/f010: 9
      timestep/f020: 6
      timestep/f030: 6
      timestep/f050: 8
      timestep/f070: 5
      timestep/f090: 8
      timestep/paper_dt: 5
    cpu_hours: 0.17740555555555557
fits:
  reference/e_diss_3periods:
    order: 0.6655450962504375
    order_from: the deterministic comparison
    a: -0.0077, 95 % regression t-CI [-0.0125, -0.0029], n = 81
    softening:
      '0.01': +0.0004, 95 % regression t-CI [-0.0020, +0.0029], n = 81
      '0.1': -0.0002, 95 % regression t-CI [-0.0029, +0.0025], n = 81
    runs: 81
    seeds: 12
    residual_sd: 0.0043516014526145215
    lack_of_fit_p: 0.238817954440803
  reference/decay_time:
    order: 0.6655450962504375
    order_from: the deterministic comparison
    a: -0.0337, 95 % regression t-CI [-0.0973, +0.0299], n = 81
    softening:
      '0.01': -0.0048, 95 % regression t-CI [-0.0376, +0.0279], n = 81
      '0.1': +0.0077, 95 % regression t-CI [-0.0286, +0.0439], n = 81
    runs: 81
    seeds: 12
    residual_sd: 0.05784491429396714
    lack_of_fit_p: 0.0648660160894143
  reference/fit_decay_time:
    order: 0.6655450962504375
    order_from: the deterministic comparison
    a: -0.0328, 95 % regression t-CI [-0.0981, +0.0324], n = 81
    softening:
      '0.01': -0.0039, 95 % regression t-CI [-0.0375, +0.0297], n = 81
      '0.1': +0.0084, 95 % regression t-CI [-0.0288, +0.0456], n = 81
    runs: 81
    seeds: 12
    residual_sd: 0.059324183822548296
    lack_of_fit_p: 0.10612465135469008
  reference/active_rate:
    order: 0.6655450962504375
    order_from: the deterministic comparison
    a: -0.0085, 95 % regression t-CI [-0.1696, +0.1526], n = 81
    softening:
      '0.01': -0.0185, 95 % regression t-CI [-0.1015, +0.0644], n = 81
      '0.1': +0.0193, 95 % regression t-CI [-0.0726, +0.1111], n = 81
    runs: 81
    seeds: 12
    residual_sd: 0.1465307722933817
    lack_of_fit_p: 0.8774960383596208
  reference/tail_rate:
    order: 0.6655450962504375
    order_from: the deterministic comparison
    a: +0.0589, 95 % regression t-CI [-0.0518, +0.1696], n = 81
    softening:
      '0.01': +0.0221, 95 % regression t-CI [-0.0349, +0.0790], n = 81
      '0.1': -0.0333, 95 % regression t-CI [-0.0964, +0.0298], n = 81
    runs: 81
    seeds: 12
    residual_sd: 0.10067261439104475
    lack_of_fit_p: 0.6922489005749979
recommended:
  reference:
    e_diss_3periods:
    - target: 0.05
      setting: softening/E0p01_f050
      fraction: 0.5
      stiffness_scale: 0.01
      seconds: 2.39
      error: -0.0027334291529186616
      interval: -0.27%, 95 % regression t-CI [-0.60, +0.06], n = 81
      bound: 0.005487853267337669
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: softening/E0p01_f050
      fraction: 0.5
      stiffness_scale: 0.01
      seconds: 2.39
      error: -0.0027334291529186616
      interval: -0.27%, 95 % regression t-CI [-0.60, +0.06], n = 81
      bound: 0.005487853267337669
      resolved: true
      converged: false
      price: 1.0
      cheapest_within: .nan
    - target: 0.01
      setting: softening/E0p01_f050
      fraction: 0.5
      stiffness_scale: 0.01
      seconds: 2.39
      error: -0.0027334291529186616
      interval: -0.27%, 95 % regression t-CI [-0.60, +0.06], n = 81
      bound: 0.005487853267337669
      resolved: true
      converged: false
      price: 1.0
      cheapest_within: .nan
    decay_time:
    - target: 0.05
      setting: softening/E0p01_f020
      fraction: 0.2
      stiffness_scale: 0.01
      seconds: 2.69
      error: -0.009088374488039373
      interval: -0.91%, 95 % regression t-CI [-4.35, +2.53], n = 81
      bound: 0.03783839824881899
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 13.86
      error: -0.004263912849375139
      interval: -0.43%, 95 % regression t-CI [-1.23, +0.38], n = 81
      bound: 0.010993052569621239
      resolved: true
      converged: false
      price: 5.152416356877323
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f010
      fraction: 0.1
      stiffness_scale: 1.0
      seconds: 21.44
      error: 0.0
      interval: +0.00%, 95 % regression t-CI [+0.00, +0.00], n = 81
      bound: 0.0
      resolved: true
      converged: true
      price: 1.546897546897547
      cheapest_within:
        setting: softening/E0p01_f020
        seconds: 2.69
        interval: -0.91%, 95 % regression t-CI [-4.35, +2.53], n = 81
        bound: 0.03783839824881899
        seeds_to_resolve: 10014
    fit_decay_time:
    - target: 0.05
      setting: softening/E0p01_f020
      fraction: 0.2
      stiffness_scale: 0.01
      seconds: 2.69
      error: -0.00806587434579095
      interval: -0.81%, 95 % regression t-CI [-4.34, +2.72], n = 81
      bound: 0.03755112322729896
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 13.86
      error: -0.0041572707842451855
      interval: -0.42%, 95 % regression t-CI [-1.24, +0.41], n = 81
      bound: 0.011058494973164502
      resolved: true
      converged: false
      price: 5.152416356877323
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f010
      fraction: 0.1
      stiffness_scale: 1.0
      seconds: 21.44
      error: 0.0
      interval: +0.00%, 95 % regression t-CI [+0.00, +0.00], n = 81
      bound: 0.0
      resolved: true
      converged: true
      price: 1.546897546897547
      cheapest_within:
        setting: softening/E0p01_f020
        seconds: 2.69
        interval: -0.81%, 95 % regression t-CI [-4.34, +2.72], n = 81
        bound: 0.03755112322729896
        seeds_to_resolve: 2342
    active_rate:
    - target: 0.05
      setting: timestep/paper_dt
      fraction: 0.33384574343428636
      stiffness_scale: 1.0
      seconds: 6.5
      error: -0.002257766573712684
      interval: -0.23%, 95 % regression t-CI [-4.51, +4.06], n = 81
      bound: 0.03804743575046914
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 13.86
      error: -0.001075336921570743
      interval: -0.11%, 95 % regression t-CI [-2.15, +1.93], n = 81
      bound: 0.018121365118047263
      resolved: true
      converged: false
      price: 2.132307692307692
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f010
      fraction: 0.1
      stiffness_scale: 1.0
      seconds: 21.44
      error: 0.0
      interval: +0.00%, 95 % regression t-CI [+0.00, +0.00], n = 81
      bound: 0.0
      resolved: true
      converged: true
      price: 1.546897546897547
      cheapest_within:
        setting: timestep/f090
        seconds: 4.285
        interval: -0.61%, 95 % regression t-CI [-12.15, +10.93], n = 81
        bound: 0.10251719667280551
        seeds_to_resolve: 6105
    tail_rate:
    - target: 0.05
      setting: timestep/paper_dt
      fraction: 0.33384574343428636
      stiffness_scale: 1.0
      seconds: 6.5
      error: 0.015651248853890205
      interval: +1.57%, 95 % regression t-CI [-1.38, +4.51], n = 81
      bound: 0.0402402106659573
      resolved: true
      converged: false
      price: .nan
      cheapest_within: .nan
    - target: 0.02
      setting: timestep/f020
      fraction: 0.2
      stiffness_scale: 1.0
      seconds: 13.86
      error: 0.0074544312761278785
      interval: +0.75%, 95 % regression t-CI [-0.66, +2.15], n = 81
      bound: 0.01916574758644439
      resolved: true
      converged: false
      price: 2.132307692307692
      cheapest_within: .nan
    - target: 0.01
      setting: timestep/f010
      fraction: 0.1
      stiffness_scale: 1.0
      seconds: 21.44
      error: 0.0
      interval: +0.00%, 95 % regression t-CI [+0.00, +0.00], n = 81
      bound: 0.0
      resolved: true
      converged: true
      price: 1.546897546897547
      cheapest_within:
        setting: softening/E0p1_f050
        seconds: 3.72
        interval: -0.89%, 95 % regression t-CI [-9.01, +7.24], n = 81
        bound: 0.0767610551450303
        seeds_to_resolve: 37034
all_engines:
  '0.01':
    setting: timestep/f010
    seconds_all_engines: 21.44
  '0.02':
    setting: timestep/f020
    seconds_all_engines: 13.86
  '0.05':
    setting: softening/E0p01_f020
    seconds_all_engines: 2.69
