# What the pipeline runs: `snakemake` (profile profiles/default) reads this file.
# Validated against workflow/schemas/config.schema.yaml. SI units (s, m, kg, N).
# Relative paths are looked up in the working directory first, then in the repository.

# Case tables: each names a base scene and its studies (cases = overrides of the scene).
studies:
  - config/studies/paper.yaml

# Engines to run every case on; `reference` (the in-house numba DEM) must be one of them
# (it is the cross-check's yardstick and the calibration's solver).
engines: [reference, liggghts, yade]
# true: leave out (with a warning) an engine whose adapter cannot be imported here.
skip_unavailable_engines: false

# Packing seeds: every case runs once per seed on every engine. DEM packings are chaotic,
# so the spread over seeds is the yardstick of every comparison.
seeds: [1, 2, 3]
# Every engine runs every seed: an engine's agreement with the reference is judged on its
# own seed spread (docs/results/agreement/; on one seed YADE's 100-sphere case looked +21 % off with nothing
# to say whether that was its seed). A slow engine may still run only the first N seeds,
# e.g. `engine_seeds: {yade: 1}` (a YADE run costs 8-30 times the reference's CPU time).
engine_seeds: {}

# Scene overrides applied to every case before the study's own (dotted keys).
# The numerical setting is measured, not assumed (docs/results/accuracy/README.md): contact
# softening E x 0.1 with a step of 0.2 of the (softened) critical step. Errors against each
# engine's converged setting (stiff, 0.1), from the pooled regression of all its runs: on the
# reference it holds 1 % on the energy dissipated in the first 3 periods (-0.10 %, 95 %
# regression t-CI [-0.34, +0.15], n = 118 runs) and 5 % on the decay time (-0.35 %, [-3.31,
# +2.62], n = 118), not shown within 2 % (that takes stiff contacts at the paper's dt, 1.3x
# its CPU; 1 % stiff at 0.2, 2.4x; both pooled, not established by a second seed sample);
# on LIGGGHTS it holds 2 % on the energy (-0.49 %, [-1.44,
# +0.46], n = 16, 3 seeds) and is not shown within 5 % on the decay time on 3 seeds; on YADE
# it is not measured by an ensemble (one bed follows its finest step to 2.9e-6 of the
# amplitude for 1 ms). It costs 4x less CPU per run than the converged setting. E x 0.01 at
# 0.2 holds the same targets on the reference at half its CPU but is left out: lead would
# reach 5.3 % of its radius in overlap at the expected impact speed, beyond the 5 % where
# Hertz's small-strain law holds.
overrides:
  stiffness_scale: 0.1
  numerics.timestep_fraction: 0.2

# Options handed to the engine adapter's run() per engine (threads of a job = mpi or threads).
engine_options:
  liggghts: {mpi: 1}
  yade: {threads: 1}

metrics:
  # Decay threshold, fraction of the initial amplitude; null = config/metrics.yaml (0.05).
  threshold: null

# Fit of ONE assumed parameter per study, with the reference solver, so that the study's
# `fit` case matches the paper's simulated decay time; the other cases are predictions.
calibration:
  enabled: true
  engine: reference
  parameter: container.damper      # N s/m, the box damper C (stand-in for rail friction)
  bracket: [0.0, 1.0]              # C = 1 N s/m: damping ratio 7.9 %, the box alone decays in 0.6 s
  seeds: [1, 2]                    # the fit matches the mean over these packing seeds
  tolerance: 0.03                  # stop when |decay time - target| < 3 % of the target
  max_evaluations: 8
  duration_factor: 1.6             # a trial runs at most 1.6 x the target (slower = not decayed)

# Engine agreement with the reference as equivalence (studies/crosscheck.py, the two
# one-sided tests of results/statistics.py): per case and measure, an engine *agrees* when
# the 90 % t-CI of its difference from the reference (paired by seed: seed k is one packing
# on every engine) lies inside +-margin x the reference's mean; it *differs* when the 95 %
# t-CI excludes 0 and lies wholly beyond the margin; otherwise it is *inconclusive*, and the
# table says how many seeds the measured spread would need to settle it. More seeds make a
# true agreement easier to show. The margins are stated here before the runs, each with why.
crosscheck:
  reference: reference
  margins:
    e_diss_3periods:
      relative: 0.015
      why: >-
        about the sum of two engines' discretisation errors at the default setting: each
        engine's energy in 3 periods lies within ~1 % of its finest setting's there
        (docs/results/accuracy/table.csv of 2026-12-23, in the git history: the reference
        +0.39 %, LIGGGHTS -0.40 %, n = 3 each; the reference's -0.12 % on 81 runs today), so a difference inside the margin is the setting's own, beyond it the model's
    decay_time:
      relative: 0.05
      why: >-
        half the smallest gap between neighbouring cases of the paper's Table 2 (ceramic
        1.0 s against steel 1.1 s: 9.5 % of their mean), so engines that agree within it
        cannot by themselves swap two neighbouring cases of the paper's studies
  # Differences measured and explained (docs/results/agreement/README.md): the report shows
  # the cause beside a case that disagrees, instead of leaving it unexplained.
  known_differences:
    liggghts:
      material/resin: >-
        a step effect of LIGGGHTS' settled resin bed at resin's default step (3.75e-6 s):
        particle dissipation in 2 periods -4.0 % of the reference's (95 % paired t-CI [-6.6,
        -1.3], n = 3), +0.6 % at half the step (95 % paired t-CI [-3.3, +4.5], n = 3); single
        resin impacts agree to 1e-15 (bench/case_ladder.py)

# Single-contact verification: one sphere dropped on the floor; the achieved restitution
# (from the energy lost in the bounce) must equal the scene's, on every engine.
verification:
  enabled: true
  scene: config/scenes/single_drop.yaml
  restitution: [0.5, 0.7, 0.9]
  tolerance: 0.02                  # absolute, on the achieved coefficient
  # Oblique impacts (studies/oblique.py) on the floor and on a free identical sphere at rest,
  # each angle with and without friction: the rebound tangential speed(s) and spin against
  # the rigid-body gross-sliding formulas, and the engines against the reference in partial slip.
  oblique:
    angles: [5, 20, 35, 50, 70, 80]   # degrees from the contact normal; gross sliding from 60.3 (e 0.9)
    targets: [wall, sphere]
    speed: 1.0                        # m/s on the wall, about the baseline's impact speeds (1.3 m/s at most)
    # Assumption: 0.1 m/s on the sphere. The line of centres turns by ~v_t t_c / 2r while the
    # spheres slide past each other, tilting the normal impulse: at 1 m/s and 80 degrees the
    # spin and the target's tangential speed are 1.0 % below the instantaneous-impact
    # formulas, at 0.1 m/s within 0.03 % (the law's restitution does not depend on speed;
    # measured 0.9000 head-on at 0.1 m/s).
    pair_speed: 0.1
    friction: 0.3                     # the baseline's steel-on-steel value
    # Assumption: e = 0.9, where the engines' friction impulse is mu times the normal one
    # (measured within 0.2 %); at 0.7 the unclipped law's attractive tail adds 4 % of spin
    # in gross sliding (+11 % at 0.5), a property of the law, not an error.
    restitution: 0.9
    gross_tolerance: 0.01             # relative, against the formulas (docs/results/agreement/)
    partial_tolerance: 0.02           # relative, engine against the reference (docs/results/agreement/)

# What accuracy costs in time (target `accuracy`): the baseline scene over time steps and
# contact softening, on every engine; each measure's error at every setting from all its
# engine's runs (studies/accuracy_pooled.py), the step's order from one bed run at every
# setting (studies/accuracy_deterministic.py). docs/results/accuracy/README.md: the tables.
accuracy:
  # Not part of `rule all`: the study characterises the method (error against CPU time per
  # setting), not the damper. Its own target: `snakemake --profile profiles/default
  # accuracy`. `enabled: true` puts it back in `all`.
  enabled: false
  study: config/studies/accuracy.yaml
  converged: timestep/f010    # the finest setting: every error is measured against it
  paper_case: timestep/paper_dt
  default_case: softening/E0p1_f020   # the `overrides` above
  engines: [reference, liggghts, yade]
  # Seeds per setting: the pooled regression's interval at a setting shrinks as
  # 1/sqrt(seeds x settings) where the model holds; the counts and what they resolved are
  # in docs/results/accuracy/README.md ("Seeds and CPU").
  seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
  engine_seeds: {liggghts: 8, yade: 3}
  # An engine that runs only some settings (YADE: 8-30x the reference's CPU per run): the
  # default, the converged setting and two between.
  engine_cases:
    yade: [timestep/f010, timestep/f020, timestep/f050, softening/E0p1_f020]
  targets: [0.01, 0.02, 0.05]
  # The measures judged (metrics.json keys; studies/accuracy_pooled.py MEASURES)
  measures: [e_diss_3periods, decay_time, fit_decay_time, active_rate, tail_rate]
  # The deterministic comparison: per seed one bed, settled once (reference, converged
  # setting), every setting started from it at rest, its step made to divide the output
  # interval; each run against the engine's finest step.
  deterministic:
    seeds: [1, 2]
    engine_seeds: {yade: 1}
    duration: 0.12            # s: past the runs' parting (34-71 ms measured) and the last of `times`
    output_interval: 1.0e-4   # s: rows at the same times for every step
    # The runs have parted when their box displacements differ by 0.1 % of the release
    # amplitude (5 um): from there on the difference is chaos, whatever the step.
    parting: 1.0e-3
    times: [0.001, 0.01, 0.1]   # s after release: each setting's error, and its order fitted
    # Stiff step fractions below the converged one, run only here; the smallest is each
    # engine's yardstick.
    finer: {reference: [0.0125, 0.025, 0.05], liggghts: [0.025, 0.05], yade: [0.05]}
    # Engine-option variants run at the default setting beside its run with the engine's
    # defaults, each against the first: YADE's mid-step samples of its dissipation tallies
    # in the first 3 box periods (engines/yade/steps.py; default every 3 steps).
    variants:
      yade:
        mid1: {midstep_release_every: 1}
        mid10: {midstep_release_every: 10}

# Hard cases that must stay numerically stable (target `stability`, not in `rule all`).
stability:
  study: config/studies/stability.yaml
  engines: [reference, liggghts, yade]

# Why the paper's trends differ (target `hypotheses`, docs/results/hypotheses/; not part of `rule all`): the
# paper's three studies under named assumption sets, each scored against the paper's
# order (config/studies/hypotheses.yaml says what supports and refutes each hypothesis).
hypotheses:
  study: config/studies/hypotheses.yaml
  # sets: [today, cn07]   # run only these sets (and those they read runs from); default all

# Forced response (target `forced`, docs/results/forced/; not part of `rule all`): the fill's effective
# mass and damping and loss factor versus Gamma = A omega^2 / g at two frequencies.
forced:
  study: config/studies/forced.yaml

# Several unknowns learned at once from a rig's traces or Table 2 (target `joint_calibration`,
# docs/results/calibration/; not part of `rule all`): the calibration file's first round by the
# run rule, then its later rounds, posterior, predictive and leave-one-out tables. Off by
# default (reading the file's traces and planning its runs costs seconds at every start):
# joint_calibration:
#   file: config/calibration/synthetic_rig.yaml
