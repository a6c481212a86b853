# Runtime settings on a Slurm cluster: snakemake --profile profiles/slurm
# Needs snakemake-executor-plugin-slurm (pip install -e .[workflow]). Each job is one
# sbatch submission. LIGGGHTS runs with engine_options.liggghts.mpi: N > 1 ask for N tasks
# of 1 cpu (resources tasks, cpus_per_task, mpi) and are started by the adapter with
# `mpirun -np N` on the job's node (single-node MPI). Other runs ask for `threads` cpus.
executor: slurm
jobs: 100
keep-going: true
show-failed-logs: true
rerun-incomplete: true
rerun-triggers: [mtime, params, input, code]
latency-wait: 30
# Small bookkeeping rules run on the submit host, not as cluster jobs.
local-cores: 1
# A job killed for time or memory (TIMEOUT, OUT_OF_MEMORY) or failed is resubmitted twice;
# the engine runs and the calibration ask for twice the time and memory on each attempt.
retries: 2
default-resources:
  # slurm_account: your_account        # set these two for your cluster
  # slurm_partition: your_partition
  # Rules without an estimate of their own (run_verification, verification_table).
  runtime: 60        # minutes
  mem_mb: 2000
# run_case and calibrate estimate runtime and mem_mb from the scene (workflow/rules/common.smk
# "Cluster resources", damper_analysis.resources); an entry here replaces the estimate, e.g.
#   set-resources:
#     run_case:
#       mem_mb: 4000
# Many short reference runs: bundled 8 to a slurm job, run side by side in it (the job asks
# for 8 CPUs, the sum of their memory, the longest of their times). Keep it at most the
# CPUs of a node. MPI runs are never grouped (run_case's `group:` names reference runs only).
group-components:
  reference_runs: 8
set-threads:
  study_metrics: 1
