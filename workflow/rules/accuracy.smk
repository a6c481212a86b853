# The accuracy-versus-cost study (target `accuracy`; docs/results/accuracy/): the cases of
# config/studies/accuracy.yaml run through the same resolve_scene / run_case /
# study_metrics rules as the paper's studies, on accuracy.engines and accuracy.seeds.
# Here each setting's errors against the engine's converged setting, the seed noise, the
# cost (wall-clock from the benchmark files, and steps), the Pareto front and the cheapest
# setting per accuracy target become one table, a plot and a recommendation.


rule accuracy_table:
    input:
        metrics=expand(rules.study_metrics.output.table, study=ACC_STUDIES),
        benchmarks=accuracy_benchmarks(),
    output:
        table=report(
            "results/accuracy/table.csv",
            caption="../report/accuracy.rst",
            category="9. Accuracy versus cost",
        ),
        front="results/accuracy/pareto.csv",
        recommended=report(
            "results/accuracy/recommended.yaml",
            caption="../report/accuracy.rst",
            category="9. Accuracy versus cost",
        ),
        measures="results/accuracy/measures.csv",
        plot=report(
            "results/plots/accuracy.png",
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
        targets=ACC.get("targets", [0.01, 0.05]),
        labels={s: {c: case.label for c, case in st.cases.items()} for s, st in ACC_STUDIES.items()},
        # (study, case, engine, seed) of each benchmark file, aligned with input.benchmarks
        bench_keys=[(s, c, e, seed) for s in ACC_STUDIES for c, e, seed in run_keys(s)],
    script:
        "../scripts/accuracy_table.py"


rule accuracy:
    default_target: False
    input:
        rules.accuracy_table.output,
    localrule: True
