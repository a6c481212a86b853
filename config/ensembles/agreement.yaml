# The agreement ensemble (docs/results/agreement/): the paper's cases on the reference and
# LIGGGHTS, each case on the seeds its cross-check needs. Overlay of config/config.yaml:
#   snakemake --profile profiles/default --configfile config/config.yaml config/ensembles/agreement.yaml
# Seeds chosen by the question (studies/seeds.py), stated before the runs: show LIGGGHTS'
# paired difference from the reference inside crosscheck.margins (1.5 % on the energy in 3
# periods, 5 % on the decay time) by the two one-sided tests at 5 % with 80 % power if the
# true difference is 0, at the per-seed spread the default run's 3 seeds measured
# (the pilot, docs/results/agreement/runs.csv). A case takes the larger of its two measures'
# counts, at least 6 and at most 24 (the budget: ~2.9 CPU-h on this machine, the sum of the
# planned runs at the default run's measured CPU per run). The seeds are 101 on, none of the
# pilot's, so each verdict comes from seeds that did not choose their own number.
engines: [reference, liggghts]
seeds:
  pilot: docs/results/agreement/runs.csv
  question: equivalence
  engines: [reference, liggghts]
  measures: {e_diss_3periods: 0.015, decay_time: 0.05}
  first: 101
  min: 6
  max: 24
  power: 0.8
  alpha: 0.05
verification:
  enabled: false
