# The hypothesis study (damper_analysis.studies.hypotheses, target `hypotheses`):
# why the paper's material and size trends differ from ours. Each *set* runs the paper's
# studies (paper.yaml: cases, fit cases, Table 2) with some of the paper's unstated
# assumptions changed, on the same packing seeds for every case of a study, on the
# reference solver, with the box damper C refitted per set and study on the fit case
# (config/config.yaml `calibration`), unless a set shares another's fit case scene.
#
# Written before the runs: every set says what it claims (`hypothesis`), what would support
# and what would refute it (`supports`, `refutes`), and the same as machine checks (`tests`,
# applied by studies/hypotheses/verdicts.py `set_verdicts`):
#   order: paper      every neighbour pair of the paper's order resolved in the paper's
#                     direction -> supported; any resolved the other way -> refuted
#   faster: [a, b]    T_a < T_b resolved -> supported; T_a > T_b resolved -> refuted
#   any_faster: [p, b]  some case p_* faster than b (as above) -> supported; all slower -> refuted
#   calibrated: true  the fit case's C matches the paper's time -> supported; target not
#                     bracketed by any C in the calibration bracket -> refuted
# anything else is "not resolved". Resolved: the paired t-test of the seed-paired
# differences (95 % paired t-CI), Holm-corrected over every comparison of the set on one
# engine and measure, at 5 % (until 2026-12-25: more than 2 standard errors, uncorrected;
# the tables of both rules are in docs/results/hypotheses/). A study whose calibration did
# not converge is "not scored". A set's overall verdict: refuted if any test is, supported
# if all are. The tests are read on the set's `measure` and on the headline measure (the
# crossing), side by side (fit: the two-regime envelope fit's time to the threshold; knee:
# the end of the phase in which the fill dissipates more than the box damper).
paper: paper.yaml
baseline: today           # the headline choice reads this set's seed spreads
engine: reference
seeds: [1, 2, 3, 4, 5, 6]  # packing seeds, shared by every case of a study (6: the study's minimum)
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
# setting: decay time +2.1 % on LIGGGHTS (95 % paired t-CI [-2.0, +6.2], n = 3) and +2.4 %
# on the reference (95 % paired t-CI [-27.7, +32.5], n = 3), energy in 3 periods -0.06 %
# (reference; 95 % paired t-CI [-0.51, +0.39], n = 3) and +0.38 % (LIGGGHTS; [+0.16, +0.60],
# n = 3): below every difference this study can
# resolve with 6 seeds (the decay time's seed spread is 3-30 %). The accuracy study's
# verdicts on the new measures are in results/accuracy/.
overrides:
  numerics.timestep_fraction: 0.5
# The set that scores best on the reference is confirmed on LIGGGHTS with the same seeds and
# the reference's calibrated C. Until 2026-12-24 that was the knee (the only set giving the
# size order; docs/results/hypotheses/README.md). Since 2026-12-25 it is the paper's law as
# LIGGGHTS can run it: eq. 2 (`tangential no_history`; it refuses eq. 4, whose viscous
# coefficient it ties to the restitution), the paper's-law set with the least mean rms_log
# on the crossing (docs/results/hypotheses/paper_law_liggghts/).
confirm: {set: paper_law_coulomb, engine: liggghts}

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
    # Text corrected on 2026-12-25 after the runs (the values and tests are as run): it
    # said ceramic and lead "move in the paper's direction relative to steel", which its
    # own values contradict: a more elastic, smoother ceramic loses less per impact and a
    # plastic, rough lead more, which moves ceramic slower and lead faster, against the
    # paper's ceramic < steel < lead. The claim tested is the one below.
    hypothesis: >-
      Real materials differ in restitution and friction as much as in density: with values
      from the literature (ceramic more elastic and smoother than steel, lead far more
      plastic and rougher), these differences, not density, set the material order, and
      the paper's order follows.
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
    # Its own runs at its own C (fitted so that the fit case's knee is the paper's time);
    # until 2026-12-25 it read today's runs at today's C. A study whose knee calibration
    # does not converge is not scored.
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

  # -- The paper's law (stated 2026-12-25, before their runs) ---------------------------------
  # The paper's own law: eq. 1 with one damping constant c_n for every contact (anchored as
  # cn07: two steel 4 mm spheres at e = 0.7, the anchor whose set gave the number order) and
  # eq. 4, the viscous friction gamma_s |v_t| sqrt(delta) capped by mu |f_n|, no spring, no
  # static stick. gamma_s is not given; its scale is the slip decay rate of a loaded contact,
  # lambda = 7/2 gamma_s sqrt(delta) / m* (model/contact_law.py slip_rate), against the box's
  # omega = 58 rad/s: for a 4 mm steel sphere resting on the floor lambda / omega = 0.10,
  # 1.0, 10 at gamma_s = 6, 60, 600 N s m^-3/2 (branch speeds 1.7, 0.17, 0.017 m/s, against
  # box speeds of 0.05-0.3 m/s). gamma_s is fitted on that scan as C is on the fit case: the
  # scan point with the least mean rms_log over the three studies (the crossing) is the
  # paper's law, and its verdict is established only if seeds 7-12 give the same one.
  paper_law_g60: &paper
    title: "The paper's law: eq. 1 (one c_n) + eq. 4, gamma_s = 60 (lambda ~ omega)"
    damping_anchor: {material: steel_45Mn2, diameter: 0.004, restitution: 0.7}
    overrides:
      contact.tangential: viscous_coulomb
      contact.tangential_damping: {particle_particle: 60.0, particle_wall: 60.0}
    hypothesis: >-
      The paper's trends come from its own contact law, which has no tangential spring:
      without static stick the bed never locks to the box, it creeps and keeps dissipating
      below the knee, so the tail in which the decay time is read is set by the fill and not
      by the box damper alone; more, smaller and stiffer spheres then damp faster.
    supports: the three paper orders resolved in the paper's direction (number n100 < n70 < n30, material ceramic < steel < lead, size d4 < d5 < d8), ceramic resolved faster than steel
    refutes: any neighbour pair of a paper order resolved the other way, or ceramic resolved slower than steel
    tests:
      - {study: number, order: paper}
      - {study: material, order: paper}
      - {study: size, order: paper}
      - {study: material, faster: [ceramic, steel]}
  paper_law_g6:
    <<: *paper
    title: "The paper's law, gamma_s = 6 (lambda ~ omega / 10: nearly free sliding)"
    overrides:
      contact.tangential: viscous_coulomb
      contact.tangential_damping: {particle_particle: 6.0, particle_wall: 6.0}
  paper_law_g600:
    <<: *paper
    title: "The paper's law, gamma_s = 600 (lambda ~ 10 omega: Coulomb above 2 cm/s)"
    overrides:
      contact.tangential: viscous_coulomb
      contact.tangential_damping: {particle_particle: 600.0, particle_wall: 600.0}
  paper_law_coulomb:
    <<: *paper
    title: "The paper's eq. 1 (one c_n) + eq. 2: pure Coulomb sliding, no spring"
    overrides:
      contact.tangential: coulomb
    hypothesis: >-
      Eq. 2 as the paper writes it, f_t = -mu f_n v_t / |v_t| (the gamma_s -> inf end of
      the scan): Coulomb sliding without a spring, whose only stick is the chatter of the
      explicit step about v_t = 0; with it the paper's trends follow.

  # The release amplitude (assumed 5 mm; the paper gives none) decides how much of the decay
  # lies above the knee mu g / omega^2 = 0.87 mm (the bed slides) and below it (the bed is
  # locked and only C acts on the whole mass). C is refitted per amplitude and study on the
  # fit case. Expected from that picture (stated before the runs): at 0.2 and 0.5 mm the
  # bed never slides, the fill is added mass, and the heavier fill decays slower: n30 <
  # n70 < n100 (the paper's reversed), resin < ceramic < steel < lead, the sizes (equal
  # mass) not resolved.
  amp_1mm: &amplitude
    title: Release from 1 mm (about the knee)
    overrides:
      container.excitation.initial_displacement: 0.001
    hypothesis: >-
      The paper's trends are a property of the release amplitude it does not state: at a
      release near or below the knee (the box's peak acceleration about mu g) the decay is
      read where the fill and the damper share the loss, and the paper's orders follow.
    supports: the three paper orders resolved in the paper's direction
    refutes: a neighbour pair of a paper order resolved the other way (below the knee expected for number, as heavier fills decay slower)
    tests:
      - {study: number, order: paper}
      - {study: material, order: paper}
      - {study: size, order: paper}
  amp_0p5mm:
    <<: *amplitude
    title: Release from 0.5 mm (below the knee)
    overrides:
      container.excitation.initial_displacement: 0.0005
  amp_0p2mm:
    <<: *amplitude
    title: Release from 0.2 mm (far below the knee)
    overrides:
      container.excitation.initial_displacement: 0.0002

  # -- Issue 26, global damping (stated 2026-12-25 by t26d, before any run) -----------------
  # The paper solves its equations "by dynamic relaxation" (docs/paper.md): such codes add
  # a global damping of each particle's motion (docs/laws.md, "Global damping"), which the
  # paper neither states nor sizes. Here it acts on the motion relative to the box (a damping
  # of the absolute velocity would brake the box through a locked bed), with the default law
  # otherwise (today's set) and C refitted per set and study on the fit case. The
  # coefficients are assumptions (see `assumptions` of each set). Expected from the picture
  # of issue 26: the damping takes energy only while the bed moves relative to the box
  # (above the knee), so it shortens the active phase most where the bed slides most (small,
  # light fills), which is the paper's number and material direction.
  global_viscous: &global_damping
    title: "Dynamic-relaxation viscous damping, alpha = 20/s relative to the box"
    overrides:
      effects.global_damping: {kind: viscous, coefficient: 20.0}
    assumptions:
      alpha: 20/s, a damping ratio alpha / (2 omega) = 0.17 at the box's omega = 58 rad/s; light against the critical damping (alpha = 2 omega_min) dynamic relaxation uses to reach a static state, strong enough to take a tenth of the bed's relative kinetic energy per box cycle
    hypothesis: >-
      The paper's runs carried the global damping of its dynamic-relaxation solver: a
      mass-proportional drag on the bed's motion relative to the box adds a loss that acts
      while the bed slides and collides, in proportion to the moving mass; with it the
      paper's three orders follow.
    supports: the three paper orders resolved in the paper's direction (number n100 < n70 < n30, material ceramic < steel < lead, size d4 < d5 < d8)
    refutes: any neighbour pair of a paper order resolved the other way
    tests:
      - {study: number, order: paper}
      - {study: material, order: paper}
      - {study: size, order: paper}
  global_local:
    <<: *global_damping
    title: "Cundall's local damping, alpha_l = 0.7 relative to the box"
    overrides:
      effects.global_damping: {kind: local, coefficient: 0.7}
    assumptions:
      alpha_l: 0.7, PFC's default local damping (Itasca), the value a dynamic-relaxation code applies unless told otherwise; YADE's examples use 0.2-0.4. A loss of 4 alpha_l of the energy of a linear oscillation per cycle (docs/laws.md), independent of frequency
    hypothesis: >-
      The paper's runs carried a dynamic-relaxation code's default local damping: a loss
      proportional to each particle's unbalanced force, independent of its speed and
      frequency, which takes most of the bed's relative motion at every impact; with it the
      paper's three orders follow.
