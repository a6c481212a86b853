# The accuracy-versus-cost study (target `accuracy`; docs/results/accuracy/): the cases of
# config/studies/accuracy.yaml run through the same resolve_scene / run_case /
# study_metrics rules as the paper's studies, on accuracy.engines and accuracy.seeds (an
# engine on its accuracy.engine_cases only). Here each measure's error at every setting
# from all runs of its engine (the pooled regression, studies/accuracy_pooled.py), its
# cost (CPU time from the benchmark files), the Pareto front and the cheapest setting per
# target. Beside them the deterministic comparison (studies/accuracy_deterministic.py, a
# study of studies/protocol.py): one bed per seed at every setting, which gives the pooled
# model the order of the step's error; its runs by the one run rule (run.smk).
from damper_analysis.studies import accuracy_deterministic, accuracy_pooled

ACC_SETTINGS = accuracy_pooled.settings_of(ACC_STUDIES)
DET = (
    accuracy_deterministic.deterministic_study(
        ACC["deterministic"],
        Path(next(iter(ACC_STUDIES.values())).base),
        {e: [(s, c) for s in ACC_STUDIES for c in ACC_STUDIES[s].cases if seeds_of(e, s, c)] for e in ACC_ENGINES},
        tuple(accuracy_case("converged")),
        tuple(accuracy_case("default_case")) if ACC.get("default_case") else None,
    )
    if ACC.get("deterministic") and ACC_STUDIES
    else None
)
DET_RUNS = DET.planned_runs(ACC_ENGINES) if DET else []
DET_KEYS = [tuple(r.keys[k] for k in DET.KEYS) for r in DET_RUNS]
DET_BED = "results/accuracy/deterministic/beds/seed{seed}.yaml"
DET_SCENE = "results/accuracy/deterministic/scenes/{dstudy}/{dcase}/seed{seed}.yaml"
DET_RUN = "results/accuracy/deterministic/runs/{dstudy}/{dcase}/{engine}/{variant}/seed{seed}"


rule accuracy_table:
    input:
        metrics=expand(rules.study_metrics.output.table, study=ACC_STUDIES),
        benchmarks=accuracy_benchmarks(),
        # the step's order for the pooled model (without a deterministic block it is fitted)
        deterministic="results/accuracy/deterministic.yaml" if DET else [],
    output:
        settings=report(
            "results/accuracy/settings.csv",
            caption="../report/accuracy.rst",
            category="9. Accuracy versus cost",
        ),
        recommended=report(
            "results/accuracy/recommended.yaml",
            caption="../report/accuracy.rst",
            category="9. Accuracy versus cost",
        ),
        table="results/accuracy/table.csv",
        summary="results/accuracy/summary.md",
        plot=report(
            "results/plots/accuracy.png",
            caption="../report/accuracy.rst",
            category="9. Accuracy versus cost",
        ),
        rates=report(
            "results/plots/accuracy_rates.png",
            caption="../report/accuracy.rst",
            category="9. Accuracy versus cost",
        ),
    log:
        "logs/accuracy_table.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        converged=accuracy_case("converged"),
        paper_case=accuracy_case("paper_case"),
        default_case=accuracy_case("default_case"),
        reference=REFERENCE,
        targets=ACC.get("targets", [0.01, 0.02, 0.05]),
        measures=ACC.get("measures", list(accuracy_pooled.MEASURES)),
        settings=ACC_SETTINGS,
        labels={f"{s}/{c}": case.label for s, st in ACC_STUDIES.items() for c, case in st.cases.items()},
        # (study, case, engine, seed) of each benchmark file, aligned with input.benchmarks
        bench_keys=[(s, c, e, seed) for s in ACC_STUDIES for c, e, seed in run_keys(s)],
    script:
        "../scripts/accuracy_table.py"


# The deterministic comparison: per seed one bed, settled once by the reference at the
# converged setting; every setting (and each engine-option variant at the default) started
# from it, each engine's runs against its finest step.
rule accuracy_bed:
    input:
        scene=lambda w: SCENE.format(
            study=accuracy_case("converged")[0], case=accuracy_case("converged")[1], seed=w.seed
        ),
    output:
        DET_BED,
    log:
        "logs/accuracy_bed/seed{seed}.log",
    conda:
        "../envs/damper.yaml"
    script:
        "../scripts/accuracy_bed.py"


rule accuracy_bed_scene:
    input:
        scene=det_scene_source,
        bed=DET_BED,
    output:
        DET_SCENE,
    log:
        "logs/accuracy_bed_scene/{dstudy}/{dcase}/seed{seed}.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        overrides=lambda w: DET.source(w.dstudy, w.dcase)[2],
        duration=DET.spec.duration if DET else None,
        output_interval=DET.spec.output_interval if DET else None,
    script:
        "../scripts/accuracy_bed_scene.py"


use rule run_case as run_accuracy_bed with:
    input:
        scene=DET_SCENE,
    output:
        trace=f"{DET_RUN}/trace.csv",
        sidecar=f"{DET_RUN}/trace.json",
        metrics=f"{DET_RUN}/metrics.json",
    log:
        f"{DET_RUN}/run.log",
    benchmark:
        "results/benchmarks/run_accuracy_bed/{dstudy}/{dcase}/{engine}/{variant}/seed{seed}.tsv"
    params:
        options=det_options,


rule accuracy_deterministic:
    input:
        traces=[rules.run_accuracy_bed.output.trace.format(**dict(zip(DET.KEYS, k))) for k in DET_KEYS],
        benchmarks=[rules.run_accuracy_bed.benchmark.format(**dict(zip(DET.KEYS, k))) for k in DET_KEYS],
        scenes=[DET_SCENE.format(dstudy=a, dcase=b, seed=s) for a, b, _, _, s in DET_KEYS],
    output:
        table="results/accuracy/deterministic.csv",
        summary="results/accuracy/deterministic.yaml",
        plot=report(
            "results/plots/accuracy_deterministic.png",
            caption="../report/accuracy_deterministic.rst",
            category="9. Accuracy versus cost",
        ),
    log:
        "logs/accuracy_deterministic.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        runs=DET_KEYS,
        scales={k: v["stiffness_scale"] for k, v in ACC_SETTINGS.items()},
        default_case=ACC.get("default_case"),
        parting=DET.spec.parting if DET else None,
        times=DET.spec.times if DET else None,
        labels={f"{s}/{c}": case.label for s, st in ACC_STUDIES.items() for c, case in st.cases.items()},
    script:
        "../scripts/accuracy_deterministic.py"


rule accuracy:
    default_target: False
    input:
        rules.accuracy_table.output,
        rules.accuracy_deterministic.output if DET else [],
    localrule: True
