# Stage 6: the figures of the report (snakemake --report report.html): decay curves per
# study as the paper's figures 3-5, Table 2 side by side, dissipation by mechanism, engine
# agreement as equivalence within a margin, and the cost of each engine.


rule plot_decay:
    input:
        traces=lambda w: runs_of(w.study, "trace"),
        runs=rules.aggregate.output.runs,
    output:
        report(
            "results/plots/decay_{study}.png",
            caption="../report/decay.rst",
            category="2. Decay curves",
            labels={"study": "{study}"},
        ),
    log:
        "logs/plot_decay/{study}.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        study=lambda w: w.study,
        info=study_info(),
        engines=ENGINES,
        seeds=SEEDS,
        runs=lambda w: run_keys(w.study),
    script:
        "../scripts/plot_decay.py"


rule plot_summary:
    input:
        summary=rules.summary.output.summary,
        runs=rules.aggregate.output.runs,
        agreement=rules.crosscheck.output.agreement,
    output:
        table2=report(
            "results/plots/table2.png",
            caption="../report/table2.rst",
            category="1. Summary",
        ),
        dissipation=report(
            "results/plots/dissipation.png",
            caption="../report/dissipation.rst",
            category="6. Dissipation by mechanism",
        ),
        agreement=report(
            "results/plots/agreement.png",
            caption="../report/agreement.rst",
            category="3. Engine agreement",
        ),
        cost=report(
            "results/plots/cost.png",
            caption="../report/cost.rst",
            category="7. Cost",
        ),
    log:
        "logs/plot_summary.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        info=study_info(),
        engines=ENGINES,
        reference=REFERENCE,
    script:
        "../scripts/plot_summary.py"


# Figures from data the runs already hold (docs/results/forced/): damping ratio and log decrement
# versus amplitude per study (every engine and seed), and the energy budget over time of
# each study's first case (reference engine, first seed).
rule plot_damping:
    input:
        metrics=lambda w: runs_of(w.study, "metrics"),
    output:
        report(
            "results/plots/damping_{study}.png",
            caption="../report/damping.rst",
            category="2. Decay curves",
            labels={"study": "{study}", "figure": "damping vs amplitude"},
        ),
    log:
        "logs/plot_damping/{study}.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        study=lambda w: w.study,
        info=study_info(),
        engines=ENGINES,
        runs=lambda w: run_keys(w.study),
    script:
        "../scripts/plot_damping.py"


rule plot_energy_budget:
    input:
        trace=lambda w: rules.run_case.output.trace.format(
            study=w.study, case=next(iter(STUDIES[w.study].cases)), engine=REFERENCE, seed=seeds_of(REFERENCE)[0]
        ),
    output:
        report(
            "results/plots/energy_{study}.png",
            caption="../report/energy.rst",
            category="6. Dissipation by mechanism",
            labels={"study": "{study}", "figure": "energy budget"},
        ),
    log:
        "logs/plot_energy_budget/{study}.log",
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        title=lambda w: f"{w.study}/{next(iter(STUDIES[w.study].cases))} on {REFERENCE}, seed {seeds_of(REFERENCE)[0]}",
    script:
        "../scripts/plot_energy_budget.py"
