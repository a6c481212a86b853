targets:
- n30:crossing@0.5
- n30:crossing@0.2
- n30:fit@0.05
- n70:crossing@0.5
- n70:crossing@0.2
- n70:fit@0.05
unknowns:
- container.damper
- restitution
- friction
kept:
- container.damper
held:
  restitution: 0.725
  friction: 0.35
seeds:
- 1
- 2
points:
  screen: 12
  design: 8
  refine1: 2
runs: 80
runs_made_now: 0
runs_failed: 0
cpu_seconds_now: 0.0
runs_made_total: 85
cpu_seconds_total: 194.2079999999999
level: 0.9
columns:
  measured:
    draws: 6400
    acceptance: 0.80628125
    autocorr_steps:
    - 23.37201773907176
    steps: 3000
    walkers: 32
    converged: true
    loo_inside: 3
    loo_targets: 3
    loo_log_predictive_density: 5.47803159004852
