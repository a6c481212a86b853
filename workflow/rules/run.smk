# Stage 2: one engine run per case x engine x seed. render -> run -> parse are one rule:
# damper_analysis.runner.run_case writes the deck (or script), the engine's own log and
# raw output, and, only when the run finished and parsed, trace.csv + trace.json and
# metrics.json, all in the run directory. A failed run raises with its log named; the
# declared outputs are then absent (Snakemake also removes any it finds), so a rerun can
# never mistake a failed case for a finished one.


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
        rundir=lambda w, output: os.path.dirname(output.trace),
    script:
        "../scripts/run_case.py"
