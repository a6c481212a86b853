# YADE beside the agreement ensemble (docs/results/agreement/README.md): an overlay after
# config/ensembles/agreement.yaml. YADE costs 5-20x the reference per run, so it runs a
# sample stated before its runs (2026-12-25, from the CPU of one measured run, 43 CPU-s on
# n30; also in docs/results/agreement/tables.py SAMPLES): number n30 on the plan's seeds
# 101-106, each paired with the ensemble's reference run of its seed. (Resin seeds 101-104,
# ~165 CPU-s a run, were in the sample as first stated and dropped before any of their runs,
# for the session's CPU.) The targets:
#   snakemake --profile profiles/default --configfile config/config.yaml \
#     config/ensembles/agreement.yaml config/ensembles/agreement_yade.yaml -- \
#     results/runs/number/n30/yade/seed{101..106}/metrics.json
engines: [reference, liggghts, yade]
engine_options:
  # The mid-step term of YADE's dissipation tallies sampled every 10 steps in the first 3
  # box periods too (default 3): the trajectory is bit-identical (the samples only read the
  # state) and the energy dissipated by 0.12 s moves by 8.7e-4 of E0 (one run,
  # docs/results/accuracy/README.md; the sample falls at a phase independent of the
  # contacts, so it is noise, not a bias): ~0.1 % of the energy in 3 periods (~0.8 E0),
  # far inside its 1.5 % margin, at 2.1 instead of 13.5 CPU s for 0.12 s of simulated time.
  # The decay time is read from the trajectory, which the setting leaves unchanged.
  yade: {threads: 1, midstep_release_every: 10}
