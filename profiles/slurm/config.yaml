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
default-resources:
  # slurm_account: your_account        # set these two for your cluster
  # slurm_partition: your_partition
  runtime: 60        # minutes
  mem_mb: 2000
set-resources:
  run_case:
    runtime: 60      # the default's longest run (YADE, 160 spheres or ceramic) is ~15 min
    mem_mb: 2000
  calibrate:
    runtime: 60      # ~8 evaluations x 2 seeds of one reference case
set-threads:
  study_metrics: 1
