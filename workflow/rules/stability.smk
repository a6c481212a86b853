# The hard cases of config/studies/stability.yaml on every engine (target `stability`,
# not part of `rule all`): snakemake --profile profiles/default stability
# Each case runs in full (case.scene(ci=False), not the tests' shortened variant) on every
# engine it lists that is also in `stability.engines`. A run writes
# results/stability/{case}/{engine}/ (run_scene.yaml, the engine's inputs, raw output and log,
# trace + metrics) through damper_analysis.runner; LIGGGHTS and YADE are asked for the
# max_overlap_ratio column (run option max_overlap; the reference always reports it). A run
# that blew up fails its job, its log naming the blow-up; the checks of the finished runs
# (stability.violations, with each engine's per_engine tolerances) become
# results/summary/stability.csv.
from damper_analysis.studies import stability as stability_study

STAB = config.get("stability") or {}
STAB_STUDY = locate(STAB["study"]) if STAB else None
STAB_CASES = {c.name: c for c in stability_study.load_cases(STAB_STUDY)} if STAB else {}
STAB_RUNS = stability_study.runs(list(STAB_CASES.values()), STAB.get("engines", []))
STAB_RUN = "results/stability/{case}/{engine}"


rule run_stability_case:
    output:
        trace=f"{STAB_RUN}/trace.csv",
        sidecar=f"{STAB_RUN}/trace.json",
        metrics=f"{STAB_RUN}/metrics.json",
    log:
        f"{STAB_RUN}/run.log",
    benchmark:
        "results/benchmarks/run_stability_case/{case}/{engine}.tsv"
    wildcard_constraints:
        case="|".join(STAB_CASES) or "(?!)",
        engine="|".join(STAB.get("engines", [])) or "(?!)",
    # cluster resources as run_case's (common.smk "Cluster resources"), from the full
    # scene; an engine without a native max_overlap_ratio (Capabilities.native_overlap:
    # LIGGGHTS, YADE) looks for it at up to a step's cost each: twice the time
    group:
        run_group
    conda:
        "../envs/damper.yaml"
    threads: engine_threads
    resources:
        tasks=slurm_tasks,
        cpus_per_task=cpus_per_task,
        mpi=mpi_launcher,
        runtime=lambda w, attempt: (1 if native_overlap(w.engine) else 2)
        * cluster_resources.run_minutes(STAB_CASES[w.case].scene(ci=False), w.engine, attempt, ranks=mpi_tasks(w)),
        mem_mb=lambda w, attempt: cluster_resources.run_mem_mb(
            STAB_CASES[w.case].scene(ci=False), w.engine, attempt, ranks=mpi_tasks(w)
        ),
    params:
        study=STAB_STUDY,
        # the resolved scene's digest: a run reruns when its own scene changes, not when
        # another case or a tolerance is edited in the study file
        scene_hash=lambda w: STAB_CASES[w.case].scene(ci=False).digest(),
        options=lambda w: {**engine_options(w), **({} if native_overlap(w.engine) else {"max_overlap": True})},
        rundir=lambda w, output: os.path.dirname(output.trace),
    script:
        "../scripts/stability_run.py"


rule stability_table:
    input:
        study=STAB_STUDY or [],
        traces=[rules.run_stability_case.output.trace.format(case=c, engine=e) for c, e in STAB_RUNS],
        sidecars=[rules.run_stability_case.output.sidecar.format(case=c, engine=e) for c, e in STAB_RUNS],
    output:
        table=report(
            "results/summary/stability.csv",
            caption="../report/stability.rst",
            category="8. Stability",
        ),
    log:
        "logs/stability_table.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        runs=STAB_RUNS,
    script:
        "../scripts/stability_table.py"


rule stability:
    default_target: False
    input:
        rules.stability_table.output,
    localrule: True
