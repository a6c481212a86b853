# The decay measures beside the headline (docs/results/hypotheses/): the threshold sensitivity of the
# paper's studies (part of `rule all`), and the hypothesis study (target `hypotheses`, not
# in `rule all`): the paper's three studies under named assumption sets
# (config/studies/hypotheses.yaml, damper_analysis.studies.hypotheses), each on its own
# packing seeds, on the reference, with the box damper C refitted per set and study as in
# calibration.smk; the best set also on LIGGGHTS (`confirm`). Everything lands in
# results/hypotheses/; the report's "What reproduces the paper" reads it.
#   snakemake --profile profiles/default hypotheses


rule threshold_table:
    input:
        runs="results/summary/runs.csv",
    output:
        report(
            "results/summary/thresholds.csv",
            caption="../report/thresholds.rst",
            category="2. Decay curves",
        ),
    log:
        "logs/threshold_table.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        info=study_info(),
        thresholds=list(sensitivity_thresholds()),
    script:
        "../scripts/threshold_table.py"


use rule resolve_scene as hyp_resolve_scene with:
    input:
        base=hyp_base,
        calibration=hyp_calibration_file,
    output:
        HYP_SCENE,
    log:
        "logs/hypotheses/resolve_scene/{hset}/{study}/{case}/seed{seed}.log",
    wildcard_constraints:
        hset="|".join(HYP_SETS) or "(?!)",
    priority: 0
    params:
        overrides=lambda w: hypotheses_lib.run_overrides(HYP_STUDY, w.hset, w.study, w.case, int(w.seed), OVERRIDES),


use rule run_case as hyp_run_case with:
    input:
        scene=HYP_SCENE,
    output:
        trace=f"{HYP_RUN}/trace.csv",
        sidecar=f"{HYP_RUN}/trace.json",
        metrics=f"{HYP_RUN}/metrics.json",
    log:
        f"{HYP_RUN}/run.log",
    benchmark:
        "results/hypotheses/benchmarks/{hset}/{study}/{case}/{engine}/seed{seed}.tsv"
    wildcard_constraints:
        hset="|".join(HYP_SETS) or "(?!)",
    priority: 0


rule hyp_calibrate:
    input:
        base=hyp_base,
    output:
        HYP_CAL,
    log:
        "logs/hypotheses/calibrate/{hset}/{study}.log",
    benchmark:
        "results/hypotheses/benchmarks/calibrate/{hset}/{study}.tsv"
    wildcard_constraints:
        hset="|".join(HYP_SETS) or "(?!)",
    conda:
        "../envs/damper.yaml"
    resources:
        runtime=lambda w, input, attempt: cluster_resources.run_minutes(
            hyp_fit_scene(w, input),
            CAL["engine"],
            attempt,
            runs=int(CAL["max_evaluations"]) * len(CAL["seeds"]),
        ),
        mem_mb=lambda w, input, attempt: cluster_resources.run_mem_mb(hyp_fit_scene(w, input), CAL["engine"], attempt),
    params:
        overrides=lambda w: hypotheses_lib.fit_overrides(HYP_STUDY, w.hset, w.study, OVERRIDES),
        case=lambda w: HYP_STUDY.set(w.hset).studies[w.study].fit,
        target=lambda w: HYP_STUDY.set(w.hset).studies[w.study].target,
        parameter=CAL.get("parameter"),
        bracket=CAL.get("bracket"),
        seeds=CAL.get("seeds"),
        tolerance=CAL.get("tolerance"),
        max_evaluations=CAL.get("max_evaluations"),
        duration_factor=CAL.get("duration_factor"),
        engine=CAL.get("engine"),
        threshold=config["metrics"]["threshold"],
        measure=lambda w: HYP_STUDY.set(w.hset).measure,
        workdir=lambda w, output: os.path.splitext(output[0])[0],
    script:
        "../scripts/calibrate.py"


rule hyp_metrics:
    input:
        traces=lambda w: hyp_traces(w.hset, "trace.csv"),
        sidecars=lambda w: hyp_traces(w.hset, "trace.json"),
        scenes=lambda w: hyp_scenes(w.hset),
    output:
        "results/hypotheses/metrics/{hset}.csv",
    log:
        "logs/hypotheses/metrics/{hset}.log",
    wildcard_constraints:
        hset="|".join(HYP_SETS) or "(?!)",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        info=lambda w: hyp_set_info(w.hset),
        threshold=config["metrics"]["threshold"],
        parameter=CAL.get("parameter") if CAL["enabled"] else None,
    script:
        "../scripts/hypothesis_metrics.py"


rule hypothesis_tables:
    input:
        study=locate(HYP["study"]) if HYP_STUDY else [],
        first_sample=locate(HYP["replicate_of"]) if HYP.get("replicate_of") else [],
        metrics=expand("results/hypotheses/metrics/{hset}.csv", hset=HYP_SETS),
        calibrations=(
            [HYP_CAL.format(hset=s, study=st) for s, st in HYP_STUDY.calibrations()]
            if HYP_STUDY and CAL["enabled"]
            else []
        ),
        cal_benchmarks=(
            [f"results/hypotheses/benchmarks/calibrate/{s}/{st}.tsv" for s, st in HYP_STUDY.calibrations()]
            if HYP_STUDY and CAL["enabled"]
            else []
        ),
        benchmarks=(
            [
                f"results/hypotheses/benchmarks/{s}/{st}/{c}/{e}/seed{seed}.tsv"
                for s in HYP_SETS
                for st, c, e, seed in HYP_STUDY.run_keys(s)
            ]
            if HYP_STUDY
            else []
        ),
    output:
        runs="results/hypotheses/runs.csv",
        cases="results/hypotheses/cases.csv",
        scores=report(
            "results/hypotheses/scores.csv",
            caption="../report/hypotheses.rst",
            category="10. What reproduces the paper",
        ),
        verdicts=report(
            "results/hypotheses/verdicts.csv",
            caption="../report/hypotheses.rst",
            category="10. What reproduces the paper",
        ),
        replication="results/hypotheses/replication.csv",
        thresholds="results/hypotheses/thresholds.csv",
        headline=report(
            "results/hypotheses/headline.yaml",
            caption="../report/hypotheses.rst",
            category="10. What reproduces the paper",
        ),
        html=report(
            "results/hypotheses/table.html",
            caption="../report/hypotheses.rst",
            category="10. What reproduces the paper",
        ),
        plot=report(
            "results/plots/hypotheses.png",
            caption="../report/hypotheses.rst",
            category="10. What reproduces the paper",
        ),
    log:
        "logs/hypotheses/tables.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        extra=OVERRIDES,
        thresholds=list(sensitivity_thresholds()),
        calibration_sets=HYP_STUDY.calibrations() if HYP_STUDY else [],
    script:
        "../scripts/hypothesis_tables.py"


rule hypothesis_envelopes:
    input:
        traces=lambda w: hyp_traces(HYP_STUDY.baseline, "trace.csv"),
        metrics=lambda w: f"results/hypotheses/metrics/{HYP_STUDY.baseline}.csv",
    output:
        report(
            "results/plots/hypotheses_envelopes.png",
            caption="../report/hypotheses.rst",
            category="10. What reproduces the paper",
        ),
    log:
        "logs/hypotheses/envelopes.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        reads=lambda w: [list(r) for r in HYP_STUDY.reads(HYP_STUDY.baseline)],
        engine=HYP_STUDY.engine if HYP_STUDY else None,
        info=lambda w: hypotheses_lib.study_info(HYP_STUDY.set(HYP_STUDY.baseline)),
        thresholds=list(sensitivity_thresholds()),
    script:
        "../scripts/hypothesis_envelopes.py"


rule hypotheses:
    default_target: False
    input:
        hypothesis_outputs(),
    localrule: True
