# The agreement ensemble (docs/results/agreement/): the paper's cases on the reference and
# LIGGGHTS, each case on the seeds its cross-check needs. Overlay of config/config.yaml:
#   snakemake --profile profiles/default --configfile config/config.yaml config/ensembles/agreement.yaml
# Seeds chosen by the question (studies/seeds.py), stated before the runs: show LIGGGHTS'
# paired difference from the reference inside crosscheck.margins (1.5 % on the energy in 3
# periods, 5 % on the decay time) by the two one-sided tests at 5 % with 80 % power if the
# true difference is 0, at the per-seed spread the default run's 3 seeds measured
# (the pilot, docs/results/agreement/runs.csv). A case takes the larger of its two measures'
# counts, at least 6 and at most 16; a measure that would need more than 2 x 16 seeds is out
# of reach and does not set the count (the budget: ~1.7 CPU-h, the planned runs at the
# default run's measured CPU per run, stop 25; the machine is shared by six sessions). The
# seeds are 101 on, none of the pilot's, so each verdict comes from seeds that did not choose
# their own number.
engines: [reference, liggghts]
seeds:
  pilot: docs/results/agreement/runs.csv
  question: equivalence
  engines: [reference, liggghts]
  measures: {e_diss_3periods: 0.015, decay_time: 0.05}
  first: 101
  min: 6
  max: 16
  reach: 2
  power: 0.8
  alpha: 0.05
verification:
  enabled: false
