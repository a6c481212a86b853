# Hard cases that must stay numerically stable (README.md "Hard cases"). Each case is the baseline scene
# with overrides; `ci` gives the shortened run used in the test suite (tests/stability),
# the pipeline's stability target runs the full `numerics`. SI units.
# Every case must show: no NaN, no particle outside the box, max overlap / radius below
# `max_overlap_ratio`, total energy never above E0 + work input by more than
# `gain_tolerance` of it, and the energy-balance residual below `balance_tolerance` of
# E0 + work input. The gain has its own bound: an engine whose tallies earn it a looser
# balance bound must still not create energy.
# `engines` (default all three) are the engines a case runs on. `per_engine: {engine: ...}`
# (in defaults and in a case, merged key by key, the case's winning) replaces
# max_overlap_ratio / balance_tolerance / gain_tolerance on that engine, and its `ci` is merged over the
# case's `ci` for that engine's test run (a slow engine's shorter run).
base_scene: ../scenes/baseline.yaml
defaults:
  max_overlap_ratio: 0.05   # 5 % of the radius: beyond that Hertz's small-strain theory no longer holds
  balance_tolerance: 1.0e-3 # the reference solver's tallies are exact to O(dt^2)
  # a gain of energy is what an instability looks like first: measured 0 in every
  # dissipative case on every engine (ci runs, one seed each); bounded by the reference's own
  # balance tolerance, so no engine may create more energy than those tallies can be off
  gain_tolerance: 1.0e-3
  ci: {numerics.duration: 0.03, numerics.settling_time: 0.05}
  per_engine:
    # YADE's tallies are second order (its mid-step pass, templates/yade/midstep.py.j2, adds
    # the half-step term Law2 leaves out; tests/stability: halving the step divides the
    # residual by 4). Measured in the ci runs at 0.1 of the critical step, one seed each:
    # ceramic 6.5e-6, resin 2.4e-5, lead 4.8e-5, mixed 7.0e-6, large 3.5e-5, violent forcing
    # 2.4e-4 (72 % of E0 + work dissipated). 3e-3 is ~10x the worst.
    yade: {balance_tolerance: 3.0e-3}
    # LIGGGHTS closes its contact dissipation from the balance: its residual proves nothing
    # (tests use violations(balance=False)); the energy-excess check keeps the defaults.
cases:
  ceramic_small_stiff:
    why: "the stiffest and lightest spheres (ceramic, 4 mm) set the smallest critical step"
    overrides: {particles.material: ceramic}
    per_engine: {yade: {ci: {numerics.settling_time: 0.02}}}  # YADE ~3x LIGGGHTS per step: a 20 ms settling
  polyacrylic_soft:
    why: "the softest material, the largest overlaps"
    overrides: {particles.material: polyacrylic_resin}
  lead_heavy:
    why: "the heaviest fill (mass ratio 26 %), strongest two-way coupling"
    overrides: {particles.material: lead}
  mixed_materials:
    why: "four materials in one box, every cross pair of moduli and masses"
    overrides:
      particles:
        material: null  # null removes the baseline's single-group keys
        diameter: null
        count: null
        seed: 3
        groups:
          - {material: steel_45Mn2, diameter: 0.004, count: 20}
          - {material: ceramic, diameter: 0.004, count: 20}
          - {material: lead, diameter: 0.004, count: 20}
          - {material: polyacrylic_resin, diameter: 0.004, count: 20}
    per_engine: {yade: {ci: {numerics.settling_time: 0.02}}}  # YADE ~3x LIGGGHTS per step: a 20 ms settling
  violent_forcing_20g:
    why: "prescribed box motion of 20 g acceleration amplitude (A = 12.4 mm at 20 Hz)"
    overrides:
      container: {mass: null, stiffness: null, damper: null,
                  excitation: {kind: harmonic, amplitude: 0.0124, frequency: 20.0,
                               initial_displacement: null}}
      effects: {damper: false}
    ci: {numerics.duration: 0.03, numerics.settling_time: 0.05}
    per_engine: {yade: {ci: {numerics.settling_time: 0.02}}}  # YADE ~3x LIGGGHTS per step: a 20 ms settling
  large_amplitude:
    why: "15 mm release, three times the baseline (peak box speed 0.95 m/s)"
    overrides: {container.excitation.initial_displacement: 0.012}
    per_engine: {yade: {ci: {numerics.settling_time: 0.02}}}  # YADE ~3x LIGGGHTS per step: a 20 ms settling
  dense_fill:
    why: "400 spheres, 58 % of the box volume, near the lattice limit: sustained contacts"
    overrides: {particles.count: 400}
    ci: {numerics.duration: 0.01, numerics.settling_time: 0.03}
  ten_thousand:
    why: "10,000 spheres in a larger box (fill 10 %), the neighbour search at scale"
    # The full run: the settling (0.15 s, the fall through the box, every sphere landing)
    # and 0.05 s of free decay, 670k steps at ~4 ms, about 45 min on one core; the
    # baseline's 1.5 s would take over 6 h and show nothing new about stability.
    overrides: {particles.count: 10000, container.inner_size: [0.15, 0.12, 0.12], container.mass: 1.0, container.stiffness: 4000.0, container.damper: 0.6,
                numerics.duration: 0.05}
    # ci: long enough that every layer of the lattice has landed on the one below (the fill
    # falls its 0.4 mm gaps layer by layer: contact dissipation 5e-2 J by 25 ms, against
    # 1e-4 J at the 4 ms this ran before), at half the stability limit to keep it ~1 min
    ci: {numerics.duration: 0.005, numerics.settling_time: 0.025, numerics.timestep_fraction: 0.5}
    engines: [reference]
  step_near_limit:
    why: "a time step at 0.9 of the stability limit"
    overrides: {numerics.timestep_fraction: 0.9}
    balance_tolerance: 2.0e-2  # accurate to O(dt^2) only: few steps per contact at 0.9
    # YADE's second-order tallies at 9x the step of the other cases (4 steps per contact):
    # measured 9.9e-4 in the ci run (0.9-1.1e-3 in tests/stability's order test); ~10x of it
    per_engine: {yade: {balance_tolerance: 1.0e-2}}
  long_conservative:
    why: "e = 1, mu = 0, no damper over a long run; energy drift must stay bounded"
    scene: ../scenes/conservative.yaml
    # The energy error of the contacts falls faster than dt^2: over the full 0.5 s the
    # reference's residual is 6.2e-4 at 0.1 of the critical step and 4.3e-5 at 0.05 (energy
    # lost, never gained: excess 5.8e-5 and 4.3e-5). Holding 1e-4 over a long run takes the
    # finer step; the 0.2 s ci run holds it at 0.1 (reference, LIGGGHTS; YADE: its own below).
    overrides: {numerics.duration: 0.5, numerics.timestep_fraction: 0.05}
    ci: {numerics.duration: 0.2, numerics.timestep_fraction: 0.1}
    balance_tolerance: 1.0e-4
    # nothing dissipates, so a drift upwards is a gain: held to the balance's 1e-4 (LIGGGHTS'
    # excess 3.7e-5 in the ci run, the reference's 5.8e-5 over the full run)
    gain_tolerance: 1.0e-4
    # YADE's residual here is its half-step sampling of kinetic against contact energy:
    # measured 3.0e-4 (excess 3.0e-4, the same drift) over its 0.1 s ci run; ~10x of it. (Before
    # the mid-step pass: 8.3e-4 over 0.2 s; the full 0.5 s run reached 2.6e-3.)
    per_engine: {yade: {balance_tolerance: 3.0e-3, gain_tolerance: 3.0e-3, ci: {numerics.duration: 0.1}}}  # one box period on YADE
