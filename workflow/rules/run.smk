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
    params:
        options=engine_options,
        rundir=lambda w, output: os.path.dirname(output.trace),
    log:
        f"{RUN}/run.log",
    benchmark:
        "results/benchmarks/run_case/{study}/{case}/{engine}/seed{seed}.tsv"
    threads: engine_threads
    resources:
        tasks=mpi_tasks,
        cpus_per_task=cpus_per_task,
        mpi=mpi_launcher,
    conda:
        "../envs/damper.yaml"
    script:
        "../scripts/run_case.py"
