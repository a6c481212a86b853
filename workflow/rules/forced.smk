# The forced-response study of config/studies/forced.yaml (target `forced`, not part of
# `rule all`): snakemake --profile profiles/default forced
# Every case (a frequency and a Gamma = A omega^2 / g) runs on every engine of the study
# that the pipeline runs (config `engines`), on its seeds: its scene resolved once per seed
# (resolve_forced_case: results/forced/scenes/{case}/seed{seed}.yaml), run by the one run
# rule (run.smk) into results/forced/{case}/{engine}/seed{seed}/ (run_scene.yaml, inputs,
# raw output and log, trace + metrics); the metrics' `forced` fit of each run
# becomes results/forced/runs.csv, their seed mean and spread results/summary/forced.csv,
# and the figures of c_eff, m_eff / m_fill and the loss factor versus Gamma
# results/report/forced_response.png. The study's resonance sweep (a force-driven box,
# with and without its fill) runs through the same rule; its steady amplitudes become
# results/forced/resonance_runs.csv, results/summary/forced_resonance.csv and
# results/summary/forced_amplitude_reduction.csv, and the figure "frequency response with
# and without particles" results/report/forced_frequency_response.png.
from damper_analysis.studies import forced as forced_study

FORCED = config.get("forced") or {}
FORCED_STUDY = forced_study.load_study(locate(FORCED["study"])) if FORCED else None
FORCED_RUNS = FORCED_STUDY.runs(ENGINES) if FORCED_STUDY else []
FORCED_RES_RUNS = FORCED_STUDY.resonance_runs(ENGINES) if FORCED_STUDY else []
FORCED_RUN = "results/forced/{case}/{engine}/seed{seed}"


use rule resolve_scene as resolve_forced_case with:
    input:
        base=lambda w: workdir_path(FORCED_STUDY.base),
        calibration=[],
    output:
        "results/forced/scenes/{case}/seed{seed}.yaml",
    log:
        "logs/resolve_scene/forced/{case}/seed{seed}.log",
    wildcard_constraints:
        case="|".join(FORCED_STUDY.all_cases) if FORCED_STUDY else "(?!)",
    params:
        overrides=lambda w: FORCED_STUDY.case_overrides(w.case, int(w.seed)),


use rule run_case as forced_run_case with:
    input:
        scene=rules.resolve_forced_case.output[0],
    output:
        trace=f"{FORCED_RUN}/trace.csv",
        sidecar=f"{FORCED_RUN}/trace.json",
        metrics=f"{FORCED_RUN}/metrics.json",
    log:
        f"{FORCED_RUN}/run.log",
    benchmark:
        "results/benchmarks/forced_run_case/{case}/{engine}/seed{seed}.tsv"
    wildcard_constraints:
        case="|".join(FORCED_STUDY.all_cases) if FORCED_STUDY else "(?!)",
        engine="|".join(ENGINES),
        seed=r"\d+",
    priority: 0


rule forced_table:
    input:
        study=FORCED_STUDY.path if FORCED_STUDY else [],
        metrics=[rules.forced_run_case.output.metrics.format(case=c, engine=e, seed=s) for c, e, s in FORCED_RUNS],
    output:
        runs="results/forced/runs.csv",
        summary=report(
            "results/summary/forced.csv",
            caption="../report/forced.rst",
            category="9. Forced response",
        ),
    log:
        "logs/forced_table.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        runs=FORCED_RUNS,
    script:
        "../scripts/forced_table.py"


rule forced_figure:
    input:
        summary=rules.forced_table.output.summary,
    output:
        figure=report(
            "results/report/forced_response.png",
            caption="../report/forced.rst",
            category="9. Forced response",
        ),
    log:
        "logs/forced_figure.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    script:
        "../scripts/forced_figure.py"


rule forced_resonance_table:
    input:
        study=FORCED_STUDY.path if FORCED_STUDY else [],
        metrics=[rules.forced_run_case.output.metrics.format(case=c, engine=e, seed=s) for c, e, s in FORCED_RES_RUNS],
    output:
        runs="results/forced/resonance_runs.csv",
        summary=report(
            "results/summary/forced_resonance.csv",
            caption="../report/forced_resonance.rst",
            category="9. Forced response",
        ),
        reduction=report(
            "results/summary/forced_amplitude_reduction.csv",
            caption="../report/forced_resonance.rst",
            category="9. Forced response",
        ),
    log:
        "logs/forced_resonance_table.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        runs=FORCED_RES_RUNS,
    script:
        "../scripts/forced_resonance_table.py"


rule forced_resonance_figure:
    input:
        summary=rules.forced_resonance_table.output.summary,
        reduction=rules.forced_resonance_table.output.reduction,
    output:
        figure=report(
            "results/report/forced_frequency_response.png",
            caption="../report/forced_resonance.rst",
            category="9. Forced response",
        ),
    log:
        "logs/forced_resonance_figure.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    script:
        "../scripts/forced_resonance_figure.py"


rule forced:
    default_target: False
    input:
        rules.forced_table.output,
        rules.forced_figure.output,
        rules.forced_resonance_table.output if FORCED_RES_RUNS else [],
        rules.forced_resonance_figure.output if FORCED_RES_RUNS else [],
    localrule: True
