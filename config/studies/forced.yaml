# The forced response of the baseline fill (docs/results/forced/; target `forced`, not in `rule all`):
# the box driven by X = A sin(2 pi f t) at each frequency and each Gamma = A omega^2 / g,
# every case on every engine and seed; the fill's effective mass and damping of
# F_p = -m_eff X'' - c_eff X' over whole cycles, its energy per cycle and loss factor
# (damper_analysis.results.forced). The bed's sliding threshold is Gamma = mu = 0.3 (a
# rigid bed sliding on the floor); one free sphere slips at 3.5 mu = 1.05 (rolling): the
# range runs from a third of the first to four times the second. SI units.
base_scene: ../scenes/baseline.yaml
description: forced response of 70 steel 4 mm spheres versus Gamma at two frequencies
assumptions:
  frequencies: 10 and 25 Hz, around the baseline box's 10 Hz natural frequency and a typical shaker band
  gamma: 0.1 ... 4, from a third of the bed's sliding threshold (mu = 0.3) to four times one sphere's slip (1.05); five values (not nine) to run the study within ~40 CPU minutes on the shared 2-core machine
  cycles: 6 periods, the first a transient (the bed settles into its cycle within 2-3 periods at Gamma > mu); 6, not 8, for the same CPU budget
  engine_seeds: LIGGGHTS on 2 of the 3 seeds, YADE on 1 (YADE ~3x the reference per step), for the same CPU budget
  engine_frequencies: YADE at 25 Hz only (a 10 Hz run took 330 s on the loaded machine), for the same CPU budget
  rows_per_cycle: 100 rows per period, so the central-difference X'' is biased by (2 pi / 100)^2 / 6 = 7e-4
  overrides: the pipeline's measured setting (config.yaml overrides, E x 0.1 at 0.2 of the critical step)
  resonance.force: 0.06 N, an empty-box resonant amplitude F0 / (C omega_n) = 3.8 mm (1.5 g, five times the bed's sliding threshold); off resonance the box stays below it
  resonance.container.damper: 0.25 N s/m, damping ratio 2 %, a lightly damped structure (resonant amplification 25) of the kind a particle damper is added to
  resonance.cycles: 16 periods, the steady amplitude fitted over the last 8 (the filled box settles from the empty box's orbit to within 2 % of its own in about 8, measured at 9.3 Hz)
  resonance.engines: the reference only, 2 seeds, and 5 frequencies, for the CPU budget (the engines' agreement on the driven box is tests/test_forced.py's, on the fill's force the Gamma sweep's)
  resonance.empty: one 4 mm sphere of a soft made-up material (E 1e8 Pa, 1e7 Pa after the study's softening; LIGGGHTS refuses below 5e6) floating at the box's centre without gravity, never reached by a wall (the box's amplitude stays below the 18 mm gap), so the box is without its fill; only its time step matters
engines: [reference, liggghts, yade]
seeds: [1, 2, 3]
engine_seeds: {liggghts: 2, yade: 1}   # the CPU budget: YADE's agreement judged by the others' spread
engine_frequencies: {yade: [25.0]}
overrides:
  stiffness_scale: 0.1
  numerics.timestep_fraction: 0.2
  container: {mass: null, stiffness: null, damper: null,
              excitation: {kind: harmonic, initial_displacement: null, amplitude: 0.001, frequency: 10.0}}
  effects: {damper: false}
frequencies: [10.0, 25.0]
gamma: [0.1, 0.3, 1.0, 2.0, 4.0]
cycles: 6
rows_per_cycle: 100

# The force-driven box swept through its resonance, with and without the fill
# (damper_analysis.studies.forced, `resonance`): the box of 0.1 kg on k = 400 N/m and
# C = 0.25 N s/m pushed by F0 sin(2 pi f t). Natural frequencies: the box alone
# sqrt(k / M) / (2 pi) = 10.07 Hz; with its fill moving rigidly with it (a locked fill,
# M + m_fill = 0.1183 kg) sqrt(k / (M + m_fill)) / (2 pi) = 9.25 Hz; a sliding fill takes
# part of its mass out of the motion, so the filled peak lies between the two, which the
# frequencies span.
resonance:
  force: 0.06
  frequencies: [8.5, 9.25, 9.65, 10.07, 11.0]
  cycles: 16
  rows_per_cycle: 50
  engines: [reference]
  seeds: [1, 2]
  overrides:
    container: {mass: 0.100, stiffness: 400.0, damper: 0.25,
                excitation: {kind: force, amplitude: null, frequency: null}}
    effects: {damper: true}
  empty:
    particles: {material: {name: soft_fill, E: 1.0e8, nu: 0.3, density: 1000.0}, diameter: 0.004, count: null}
    effects: {gravity: false, settling: false}
    numerics.settling_time: null
