# Stages 4-5: aggregate the runs over seeds (mean and spread per case and engine), then
# cross-check every engine against the reference on every case and measure (equivalence
# within the margins of config `crosscheck`, seeds paired), and compare each study's trend (rank order) with the paper's. The results land
# in results/summary.csv (one row per study x case x engine) and Table 2 side by side.


rule aggregate:
    input:
        metrics=expand(rules.study_metrics.output.table, study=STUDIES),
        calibration=calibration_files(),
    output:
        runs="results/summary/runs.csv",
        cases="results/summary/cases.csv",
    log:
        "logs/aggregate.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        info=study_info(),
    script:
        "../scripts/aggregate.py"


rule crosscheck:
    input:
        runs=rules.aggregate.output.runs,
        cases=rules.aggregate.output.cases,
    output:
        agreement=report(
            "results/summary/agreement.csv",
            caption="../report/agreement.rst",
            category="3. Engine agreement",
        ),
        trend="results/summary/trend.csv",
    log:
        "logs/crosscheck.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        info=study_info(),
        reference=REFERENCE,
        margins={m: v["relative"] for m, v in config["crosscheck"]["margins"].items()},
        known=config["crosscheck"].get("known_differences", {}),
    script:
        "../scripts/crosscheck.py"


rule summary:
    input:
        cases=rules.aggregate.output.cases,
        agreement=rules.crosscheck.output.agreement,
        trend=rules.crosscheck.output.trend,
    output:
        summary=report(
            "results/summary.csv",
            caption="../report/summary.rst",
            category="1. Summary",
        ),
        table2=report(
            "results/summary/table2.csv",
            caption="../report/table2.rst",
            category="1. Summary",
        ),
        table2_html=report(
            "results/summary/table2.html",
            caption="../report/table2.rst",
            category="1. Summary",
        ),
    log:
        "logs/summary.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        info=study_info(),
        engines=ENGINES,
        reference=REFERENCE,
    script:
        "../scripts/summary.py"


rule calibration_table:
    input:
        calibration_files(),
    output:
        table=report(
            "results/summary/calibration.csv",
            caption="../report/calibration.rst",
            category="4. Calibration",
        ),
        plot=report(
            "results/plots/calibration.png",
            caption="../report/calibration.rst",
            category="4. Calibration",
        ),
    log:
        "logs/calibration_table.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    script:
        "../scripts/calibration_table.py"


# A seed plan (config `seeds` as a plan, studies/seeds.py): the table behind each case's
# seed count, for the record (the counts themselves are fixed when the workflow is planned).
rule seed_plan:
    output:
        "results/summary/seed_plan.csv",
    log:
        "logs/seed_plan.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        spec=lambda w: {**config["seeds"], "pilot": locate(config["seeds"]["pilot"])},
        cases=[[s, c] for s, study in STUDIES.items() for c in study.cases],
    script:
        "../scripts/seed_plan.py"
