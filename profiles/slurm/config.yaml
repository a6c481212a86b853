# Runtime settings on a Slurm cluster: snakemake --profile profiles/slurm
# Needs snakemake-executor-plugin-slurm (pip install -e .[workflow]). Each job is one
# sbatch submission; LIGGGHTS runs with engine_options.liggghts.mpi: N > 1 ask for N
# tasks and are started by the adapter with `mpirun -np N` inside their allocation.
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
    runtime: 240     # a 3 s YADE case of 160 spheres is ~1-2 h
    mem_mb: 2000
  calibrate:
    runtime: 240
set-threads:
  study_metrics: 1
