# The hypothesis study (issue 11; damper_analysis.studies.hypotheses, target `hypotheses`):
# why the paper's material and size trends differ from ours. Each *set* runs the paper's
# studies (paper.yaml: cases, fit cases, Table 2) with some of the paper's unstated
# assumptions changed, on the same packing seeds for every case of a study, on the
# reference solver, with the box damper C refitted per set and study on the fit case
# (config/config.yaml `calibration`), unless a set shares another's fit case scene.
#
# Written before the runs: every set says what it claims (`hypothesis`), what would support
# and what would refute it (`supports`, `refutes`), and the same as machine checks (`tests`,
# applied by studies/hypotheses.py `apply_test`):
#   order: paper      every neighbour pair of the paper's order resolved in the paper's
#                     direction -> supported; any resolved the other way -> refuted
#   faster: [a, b]    T_a < T_b by more than 2 standard errors of the seed-paired
#                     differences -> supported; T_a > T_b by as much -> refuted
#   any_faster: [p, b]  some case p_* faster than b (as above) -> supported; all slower -> refuted
#   calibrated: true  the fit case's C matches the paper's time -> supported; target not
#                     bracketed by any C in the calibration bracket -> refuted
# anything else is "not resolved". A set's overall verdict: refuted if any test is,
# supported if all are. The decay time of the tests is the set's `measure` (fit: the
# two-regime envelope fit's time to the threshold; knee: the end of the active phase).
paper: paper.yaml
baseline: today           # the headline choice reads this set's seed spreads
engine: reference
seeds: [1, 2, 3, 4, 5, 6]  # packing seeds, shared by every case of a study (6: issue 11's minimum)
# The decay time every set reads (and its calibration fits) unless it names its own: the
# two-regime fit's time to 5 %. It reads the same peaks as the crossing, and it exists
# even when a slow case's run ends before its tail reaches the threshold (read from the
# fitted tail), so no case of any set is censored by the run's fixed length. scores.csv
# holds every set's scores on the crossing and on the knee as well.
measure: fit
bootstrap: {resamples: 2000, seed: 0}
# Every run of this study, after config/config.yaml's `overrides` (E x 0.1): a step of 0.5
# of the softened critical step instead of 0.2, 2.5x fewer steps. The accuracy study
# (README, "What accuracy costs") measured at E x 0.1, 0.5 against each engine's converged
# setting: decay time +2.1 +/- 1.9 % on LIGGGHTS and +2.4 +/- 14 % (not resolved) on the
# reference, energy in 3 periods -0.06 +/- 0.21 % (reference) and +0.38 +/- 0.10 %
# (LIGGGHTS), 2 standard errors over 3 seeds: below every difference this study can
# resolve with 6 seeds (the decay time's seed spread is 3-30 %). The accuracy study's
# verdicts on the new measures are in results/accuracy/.
overrides:
  numerics.timestep_fraction: 0.5
# The set that scores best on the reference, confirmed on LIGGGHTS with the same seeds and
# the reference's calibrated C. Chosen after the reference runs of every set (2026-12-24,
# docs/results/hypotheses/): the knee and rolling_low tie on the highest mean Kendall tau
# over the three studies on their own measures (0.22; every other set <= 0); the knee is
# confirmed because it is the only set that gives the size order, the trend no other set
# reproduces (rolling_low's tau comes from the number study, whose order other sets give
# too). It reads today's runs, so confirming it runs today's cases on LIGGGHTS.
confirm: {engine: liggghts, set: knee}

assumptions:  # what the sets assume beyond paper.yaml and the base scene
  seeds: 6 packing seeds per case; with the headline measure's ~1-5 % spread a difference of ~2-4 % is resolved at 2 standard errors
  damping_anchor: the paper's c_n is one constant for every contact; its value is not given, so it is anchored on the contact of two 4 mm steel spheres at restitution 0.5, 0.7 and 0.9, the range measured for hard steel at these speeds
  literature values: restitution and friction per material are taken from ranges reported for such spheres (sources at each set); the paper's own materials were not measured, so they are a hypothesis, not a measurement
  rolling_friction: 0.01 (a hard, smooth sphere) and 0.05 (a rough or slightly aspherical one), CDT model (torque mu_r r F_n), both contact types
  size_box: 42 x 22 x 26 mm, the nearest box to 40 x 24 x 24 in which no diameter of the size study divides any side (42/8 = 5.25, 22/8 = 2.75, 26/8 = 3.25; 42/5, 22/5, 26/5 and 22/4, 26/4, 42/4 not whole); volume +4.3 % (fill fraction 9.2 % instead of 9.6 %, same spheres)
  ceramic sweep: restitution 0.5-0.9 and friction 0.1-0.6 cover what is plausible for alumina or porcelain spheres on each other and on steel

sets:
  today:
    title: Today's assumptions
    hypothesis: >-
      One restitution (0.7) and one friction (0.3) for every material and size, the
      40 x 24 x 24 mm box and the decay read at 5 % of the initial amplitude reproduce the
      paper's three trends.
    supports: every study's paper order with every neighbour pair resolved (> 2 SE) in the paper's direction
    refutes: any neighbour pair of a paper order resolved the other way (the default run showed ceramic slower than steel and 8 mm faster than 4 mm)
    tests:
      - {study: number, order: paper}
      - {study: material, order: paper}
      - {study: size, order: paper}

  cn05: &cn
    title: Constant damping c_n (steel 4 mm at e = 0.5)
    damping_anchor: {material: steel_45Mn2, diameter: 0.004, restitution: 0.5}
    hypothesis: >-
      The paper's law has one damping constant c_n for every contact (eq. 1). Its
      restitution then depends on c_n / sqrt(m* k_n) ~ (rho E* r^3.5)^-1/2: lower for the
      lighter ceramic than for steel, higher for larger spheres. With it, ceramic damps
      faster than steel and smaller spheres damp better, as the paper reports.
    supports: the size order (4 < 5 < 8 mm) resolved and ceramic faster than steel resolved; the number order kept
    refutes: 8 mm resolved faster than 4 or 5 mm, or ceramic resolved slower than steel
    tests:
      - {study: number, order: paper}
      - {study: size, order: paper}
      - {study: material, faster: [ceramic, steel]}
      - {study: material, order: paper}
  cn07:
    <<: *cn
    title: Constant damping c_n (steel 4 mm at e = 0.7)
    damping_anchor: {material: steel_45Mn2, diameter: 0.004, restitution: 0.7}
  cn09:
    <<: *cn
    title: Constant damping c_n (steel 4 mm at e = 0.9)
    damping_anchor: {material: steel_45Mn2, diameter: 0.004, restitution: 0.9}

  literature:
    title: Restitution and friction per material (literature ranges)
    studies: [material]   # the claim is about materials; number and size keep today's steel
    hypothesis: >-
      Real materials differ in restitution and friction as much as in density: with values
      from the literature, ceramic (hard, elastic, smooth) and lead (plastic, high friction)
      move in the paper's direction relative to steel, and the paper's material order follows.
    supports: the material order resolved in the paper's direction (ceramic < steel < lead < resin)
    refutes: ceramic resolved slower than steel, or lead resolved faster than steel
    # Both contact types get the material's value (the walls are steel). Ranges at impact
    # speeds of 0.1-1 m/s: hard steel spheres e 0.85-0.95 (Kuwabara & Kono 1987, Jpn. J.
    # Appl. Phys. 26, 1230), sliding friction 0.1-0.2 in oblique sphere impacts (Lorenz,
    # Tuozzolo & Louge 1997, Exp. Mech. 37, 292); alumina e 0.9-0.98 (Kharaz, Gorham &
    # Salman 2001, Powder Technol. 120, 281), hard brittle spheres mu ~0.1 (glass 0.092,
    # Foerster, Louge, Chang & Allia 1994, Phys. Fluids 6, 1108); lead yields at a few
    # cm/s, e 0.1-0.3 at these speeds (Johnson 1985, Contact Mechanics, ch. 11; Goldsmith
    # 1960, Impact), friction of soft metals on steel 0.4-0.6 (Bowden & Tabor 1950, The
    # Friction and Lubrication of Solids); polymer spheres e 0.8-0.9 and mu 0.25-0.4
    # (cellulose acetate 0.87 and 0.25, Foerster et al. 1994; PMMA on steel ~0.4).
    case_overrides:
      material:
        steel:
          contact.restitution: {particle_particle: 0.9, particle_wall: 0.9}
          contact.friction: {particle_particle: 0.15, particle_wall: 0.15}
        ceramic:
          contact.restitution: {particle_particle: 0.95, particle_wall: 0.95}
          contact.friction: {particle_particle: 0.1, particle_wall: 0.1}
        lead:
          contact.restitution: {particle_particle: 0.25, particle_wall: 0.25}
          contact.friction: {particle_particle: 0.5, particle_wall: 0.5}
        resin:
          contact.restitution: {particle_particle: 0.85, particle_wall: 0.85}
          contact.friction: {particle_particle: 0.35, particle_wall: 0.35}
    tests:
      - {study: material, order: paper}
      - {study: material, faster: [ceramic, steel]}
      - {study: material, faster: [steel, lead]}

  size_box:
    title: Size study in a box no diameter divides
    studies: [size]
    hypothesis: >-
      The 40 x 24 x 24 mm box is exactly 5 x 3 x 3 diameters of the 8 mm spheres, which can
      then lock into a lattice; in a box no diameter divides, the 8 mm bed is as loose as
      the others and decays slowest, as in the paper.
    supports: the size order resolved (4 < 5 < 8 mm), in particular 5 mm faster than 8 mm
    refutes: 8 mm resolved faster than 5 mm
    study_overrides:
      size: {container.inner_size: [0.042, 0.022, 0.026]}
    tests:
      - {study: size, order: paper}
      - {study: size, faster: [d5, d8]}

  rolling_low: &rolling
    title: Rolling resistance mu_r = 0.01
    hypothesis: >-
      Rolling resistance, which the paper does not mention, takes energy out of spheres that
      roll on the floor and on each other in the tail, where the bed no longer slides; it
      changes the trends the tail dominates (material and size) towards the paper's.
    supports: an order of the paper's resolved that today's set does not resolve or gets wrong
    refutes: the same orders as today's, or a paper order resolved the other way
    overrides:
      effects.rolling_resistance: true
      contact.rolling_friction: {particle_particle: 0.01, particle_wall: 0.01}
    tests:
      - {study: number, order: paper}
      - {study: material, order: paper}
      - {study: size, order: paper}
  rolling_high:
    <<: *rolling
    title: Rolling resistance mu_r = 0.05
    overrides:
      effects.rolling_resistance: true
      contact.rolling_friction: {particle_particle: 0.05, particle_wall: 0.05}

  knee:
    title: The paper's time is the end of the active phase
    measure: knee
    # Today's runs read at the knee; the knee's own calibration (C fitted so that the fit
    # case's knee is the paper's time) decides the `calibrated` tests. The knee depends on
    # C only through the damper's share of the active phase's loss, so the orders are read
    # at today's C; if a calibration does converge, its C is reported beside them.
    share_all: today
    hypothesis: >-
      The paper's "time for the amplitude to decay to zero" is where its plotted curves stop
      visibly shrinking: the end of the active phase (the knee), not a threshold deep in the
      damper's tail. Read there (with C refitted so that the fit case's knee is the paper's
      time), the three trends follow.
    supports: C can bring the fit cases' knee to the paper's times, and the three orders resolved in the paper's direction
    refutes: no C in the bracket brings a fit case's knee to the paper's time, or a paper order resolved the other way
    tests:
      - {study: number, calibrated: true}
      - {study: material, calibrated: true}
      - {study: size, calibrated: true}
      - {study: number, order: paper}
      - {study: material, order: paper}
      - {study: size, order: paper}

  ceramic_sweep:
    title: Ceramic's restitution x friction against today's steel
    studies: [material]
    keep_cases: {material: [steel]}
    shared: {material: {steel: today}}
    calibration: {from: today}       # the fit case (steel) is today's very scene
    sweep: {study: material, case: ceramic, restitution: [0.5, 0.7, 0.9], friction: [0.1, 0.3, 0.6]}
    hypothesis: >-
      Some plausible contact parameters make Table 1's ceramic (2300 kg/m3, 5.4 % of the box
      mass) damp faster than steel (18.3 %) with steel's today's parameters.
    supports: at least one (restitution, friction) of the sweep resolved faster than steel
    refutes: every point of the sweep resolved slower than steel (then no plausible contact parameters do it, and the paper's ceramic result needs something else, e.g. a different density)
    tests:
      - {study: material, any_faster: [ceramic, steel]}

  # Suggested by the work (stated before their runs): the two candidate causes of the size
  # reversal together.
  cn07_box:
    title: Constant damping c_n (0.7) and a box no diameter divides
    studies: [size]
    damping_anchor: {material: steel_45Mn2, diameter: 0.004, restitution: 0.7}
    study_overrides:
      size: {container.inner_size: [0.042, 0.022, 0.026]}
    hypothesis: >-
      Both together: the constant damping constant makes larger spheres more elastic and
      the non-dividing box lets the 8 mm bed move as the others do; the size order follows.
    supports: the size order resolved (4 < 5 < 8 mm)
    refutes: a neighbour pair of the size order resolved the other way
    tests:
      - {study: size, order: paper}
