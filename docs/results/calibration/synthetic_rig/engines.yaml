spec: synthetic_rig.yaml
model: default
column: measured
point: posterior mean (held unknowns at their held values)
values:
  container.damper: 0.3984028271260505
  restitution: 0.725
  friction: 0.35
seeds:
- 1
- 2
- 3
margin_relative: 0.05
tost_alpha_per_target: 0.008333333333333333
cpu_seconds_now:
  reference: 0.5
  liggghts: 0.6
when: 2026-12-25 11:52 UTC
