converged:
- timestep
- f010
targets:
- 0.01
- 0.05
recommended:
  reference:
    '0.01':
      study: timestep
      case: f020
      seconds: 17.939999999999998
      error_bound: 0.02107722079479071
      verdict: within noise
      resolved: false
      why: decay_time error -0.15% is not resolved (2 standard errors = 1.96%, n = 3)
    '0.05':
      study: timestep
      case: f020
      seconds: 17.939999999999998
      error_bound: 0.02107722079479071
      verdict: meets
      resolved: true
  liggghts:
    '0.01':
      study: softening
      case: E0p01_f020
      seconds: 10.943333333333333
      error_bound: 0.10390559943050542
      verdict: within noise
      resolved: false
      why: decay_time error +0.75% is not resolved (2 standard errors = 9.64%, n = 3)
    '0.05':
      study: timestep
      case: f070
      seconds: 11.043333333333331
      error_bound: 0.016872029694092523
      verdict: meets
      resolved: true
  all_engines:
    '0.01':
      study: timestep
      case: f010
      seconds_all_engines: 122.51666666666667
      verdict: meets
    '0.05':
      study: softening
      case: E0p1_f050
      seconds_all_engines: 16.62666666666667
      verdict: within noise
