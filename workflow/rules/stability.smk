# The hard cases of config/studies/stability.yaml on every engine (target `stability`,
# not part of `rule all`): snakemake --profile profiles/default stability
# Each case runs in full (its scene and overrides, not the tests' shortened `ci` variant),
# resolved once (resolve_stability_case: results/stability/{case}/scene.yaml), on every
# engine it lists that is also in `stability.engines`, by the one run rule (run.smk): a
# run writes results/stability/{case}/{engine}/ (run_scene.yaml, the engine's inputs, raw
# output and log, trace + metrics); LIGGGHTS and YADE are asked for the
# max_overlap_ratio column (run option max_overlap; the reference always reports it). A run
# that blew up fails its job, its log naming the blow-up; the checks of the finished runs
# (stability.violations, with each engine's per_engine tolerances) become
# results/summary/stability.csv.
from damper_analysis.studies import stability as stability_study

STAB = config.get("stability") or {}
STAB_STUDY = locate(STAB["study"]) if STAB else None
STAB_SPEC = stability_study.load_study(STAB_STUDY) if STAB else None  # studies/protocol.py
STAB_CASES = {c.name: c for c in STAB_SPEC.cases} if STAB_SPEC else {}
STAB_RUNS = [(r.keys["case"], r.engine) for r in STAB_SPEC.planned_runs(STAB.get("engines", []))] if STAB_SPEC else []
STAB_RUN = "results/stability/{case}/{engine}"


use rule resolve_scene as resolve_stability_case with:
    input:
        base=lambda w: workdir_path(STAB_CASES[w.case].scene_path),
        calibration=[],
    output:
        "results/stability/{case}/scene.yaml",
    log:
        "logs/resolve_scene/stability/{case}.log",
    wildcard_constraints:
        case="|".join(STAB_CASES) or "(?!)",
    params:
        overrides=lambda w: STAB_CASES[w.case].overrides,


use rule run_case as run_stability_case with:
    input:
        scene=rules.resolve_stability_case.output[0],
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
    priority: 0
    # cluster resources as run_case's (common.smk "Cluster resources"), from the full
    # scene; an engine without a native max_overlap_ratio (Capabilities.native_overlap:
    # LIGGGHTS, YADE) looks for it at up to a step's cost each: twice the time
    resources:
        tasks=slurm_tasks,
        cpus_per_task=cpus_per_task,
        mpi=mpi_launcher,
        runtime=lambda w, input, attempt: (1 if native_overlap(w.engine) else 2) * run_case_runtime(w, input, attempt),
        mem_mb=run_case_mem_mb,
    params:
        options=lambda w: {**engine_options(w), **({} if native_overlap(w.engine) else {"max_overlap": True})},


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
