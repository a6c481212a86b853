spec: table2.yaml
model: mindlin
column: measured
point: posterior mean (held unknowns at their held values)
values:
  container.damper[material]: 0.6170362497416771
  container.damper[number]: 0.8067356455880229
  container.damper[size]: 0.3645263292540859
  restitution: 0.7256848562326769
  friction: 0.44671576194806273
seeds:
- 1
- 2
- 3
margin_relative: 0.05
tost_alpha_per_target: 0.016666666666666666
cpu_seconds_now:
  reference: 49.0
  liggghts: 59.0
when: 2026-12-25 12:39 UTC
