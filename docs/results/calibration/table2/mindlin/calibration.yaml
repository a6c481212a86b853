targets:
- number/n30:fit@0.05
- number/n70:fit@0.05
- number/n100:fit@0.05
- material/steel:fit@0.05
- material/ceramic:fit@0.05
- material/lead:fit@0.05
- material/resin:fit@0.05
- size/d4:fit@0.05
- size/d5:fit@0.05
- size/d8:fit@0.05
unknowns:
- container.damper[material]
- container.damper[number]
- container.damper[size]
- restitution
- friction
kept:
- container.damper[material]
- container.damper[number]
- container.damper[size]
- restitution
- friction
held: {}
seeds:
- 1
- 2
points:
  design: 5
runs: 100
runs_made_now: 0
runs_failed: 0
cpu_seconds_now: 0.0
runs_made_total: 105
cpu_seconds_total: 364.297
level: 0.9
columns:
  measured:
    draws: 7200
    acceptance: 0.22558333333333333
    autocorr_steps:
    - 48.508587963817995
    - 125.1783368238883
    - 129.89422595288826
    - 131.7131436453528
    - 137.4554884628782
    steps: 2500
    walkers: 24
    converged: false
    loo_inside: 8
    loo_targets: 10
    loo_log_predictive_density: -3.0263489435416346
