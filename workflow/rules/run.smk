# Stage 2: one engine run per case x engine x seed. render -> run -> parse are one rule:
# damper_analysis.runner.run_case writes the deck (or script), the engine's own log and
# raw output, and, only when the run finished and parsed, trace.csv + trace.json and
# metrics.json, all in the run directory. A failed run raises with its log named; the
# declared outputs are then absent (Snakemake also removes any it finds), so a rerun can
# never mistake a failed case for a finished one.
#
# This is the one run rule of every study: each derives its own with `use rule run_case
# as ... with:` (its resolved scene as input, its run folder as output; verification,
# stability, hypotheses, forced), so every run is planned, resourced and logged alike by
# the one script. A run's scene is always a resolved file (`resolve_scene` and the rules
# derived from it). The script runs each (scene, run folder) pair of its input and
# output lists in turn: a rule whose `scene` and outputs are expanded over the seeds of a
# case runs them as one job, the change that batching the seeds needs (CONTRIBUTING.md
# "Adding a study").


rule run_case:
    input:
        scene=SCENE,
    output:
        trace=f"{RUN}/trace.csv",
        sidecar=f"{RUN}/trace.json",
        metrics=f"{RUN}/metrics.json",
    log:
        f"{RUN}/run.log",
    benchmark:
        "results/benchmarks/run_case/{study}/{case}/{engine}/seed{seed}.tsv"
    # before the verification's short runs, which then fill the cores at the end
    priority: 10
    # Cluster resources from the scene size (common.smk "Cluster resources"); reference
    # runs are grouped so that many short ones do not flood the scheduler.
    group:
        run_group
    conda:
        "../envs/damper.yaml"
    threads: engine_threads
    resources:
        tasks=slurm_tasks,
        cpus_per_task=cpus_per_task,
        mpi=mpi_launcher,
        runtime=run_case_runtime,
        mem_mb=run_case_mem_mb,
    params:
        options=engine_options,
    script:
        "../scripts/run_case.py"
