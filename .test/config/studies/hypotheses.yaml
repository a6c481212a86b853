# A test fixture of the hypothesis study (tests/test_hypotheses.py, CI): the tiny studies
# (tiny.yaml) under three sets on two seeds, so that every stage runs in a few minutes.
# Not physics: the tiny box and its `paper:` values are stand-ins.
paper: tiny.yaml
baseline: today
engine: reference
seeds: [1, 2]
bootstrap: {resamples: 200, seed: 0}
confirm: {engine: liggghts, set: today}
sets:
  today:
    title: Today's assumptions (tiny)
    hypothesis: the tiny studies follow their stand-in paper orders
    supports: both orders resolved in the paper's direction
    refutes: either resolved the other way
    tests:
      - {study: number, order: paper}
      - {study: material, order: paper}
  cn09:
    title: Constant damping c_n (steel 4 mm at e = 0.9)
    damping_anchor: {material: steel_45Mn2, diameter: 0.004, restitution: 0.9}
    studies: [material]   # its one test is on the material study: the number runs fed nothing
    hypothesis: resin damps faster than steel under one damping constant
    supports: resin resolved faster than steel
    refutes: resin resolved slower than steel
    tests:
      - {study: material, faster: [resin, steel]}
  resin_sweep:
    title: Resin's restitution x friction against today's steel
    studies: [material]
    keep_cases: {material: [steel]}
    shared: {material: {steel: today}}
    calibration: {from: today}
    sweep: {study: material, case: resin, restitution: [0.5, 0.9], friction: [0.3]}
    hypothesis: some resin contact parameters make it damp faster than steel
    supports: one sweep point resolved faster than steel
    refutes: every point resolved slower
    tests:
      - {study: material, any_faster: [resin, steel]}
