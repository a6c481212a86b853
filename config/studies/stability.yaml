# Hard cases that must stay numerically stable (README.md "Hard cases"). Each case is the baseline scene
# with overrides; `ci` gives the shortened run used in the test suite (tests/stability),
# the pipeline's stability target runs the full `numerics`. SI units.
# Every case must show: no NaN, no particle outside the box, max overlap / radius below
# `max_overlap_ratio`, total energy never above E0 + work input (+ tolerance), and the
# energy-balance residual below `balance_tolerance` of E0 + work input.
# `engines` (default all three) are the engines a case runs on. `per_engine: {engine: ...}`
# (in defaults and in a case, merged key by key, the case's winning) replaces
# max_overlap_ratio / balance_tolerance on that engine, and its `ci` is merged over the
# case's `ci` for that engine's test run (a slow engine's shorter run).
base_scene: ../scenes/baseline.yaml
defaults:
  max_overlap_ratio: 0.05   # 5 % of the radius: beyond that Hertz's small-strain theory no longer holds
  balance_tolerance: 1.0e-3 # the reference solver's tallies are exact to O(dt^2)
  ci: {numerics.duration: 0.03, numerics.settling_time: 0.05}
  per_engine:
    # YADE's residual is its O(dt) tally error (Law2 counts dissipation with the velocity
    # half a step before the kick; stored energies use half-step velocities): measured up to
    # 1.25 % of E0 + work input in the ci runs at 0.1 of the critical step (violent forcing,
    # 72 % of it dissipated), 0.69 % at half that step. Dissipation never exceeds E0 + work.
    # First order verified: halving the step halves it (tests/stability, step_near_limit: 2.1x).
    yade: {balance_tolerance: 3.0e-2}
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
    # YADE's O(dt) tally error at 9x the step of the other cases (4 steps per contact):
    # 9 x the 1.7 % of the dissipated energy at 0.1 = 15 %; measured 10.8 % of E0 (full run)
    per_engine: {yade: {balance_tolerance: 0.15}}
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
    # nothing dissipates: YADE's residual is its half-step sampling of kinetic against
    # contact energy, 8.3e-4 (excess 5.9e-4) at 0.1 of the critical step, 6.0e-4 (1.9e-4) at 0.05,
    # over the 0.2 s ci run; the full 0.5 s run reaches 2.6e-3 (the reference 6.2e-4 against 1e-4)
    per_engine: {yade: {balance_tolerance: 2.0e-3, ci: {numerics.duration: 0.1}}}  # one box period on YADE
