# A calibration of several unknowns at once (target `joint_calibration`, not part of
# `rule all`; docs/results/calibration/): the calibration file of config
# `joint_calibration.file` (config/calibration/*.yaml, damper_analysis.studies.joint_calibration),
# its first round's runs (the screening's trajectories, or the design) by the one run rule
# (run.smk, derived below), each model choice's scenes resolved once; then per model the
# calibration itself (workflow/scripts/joint_calibration.py), which reads those run folders,
# runs its later rounds (the design after a screening, the refinement points) into folders
# of the same layout, and writes the posterior, predictive and leave-one-out tables and the
# figures in results/joint_calibration/<name>/<model>/.
#   snakemake --profile profiles/default joint_calibration


use rule resolve_scene as jcal_resolve_scene with:
    input:
        base=lambda w: workdir_path(jcal_run(w).base),
        calibration=[],
    output:
        JCAL_SCENE,
    log:
        f"{JCAL_ROOT}/{{model}}/logs/resolve_scene/{{case}}/{{point}}/seed{{seed}}.log",
    wildcard_constraints:
        **JCAL_CONSTRAINTS,
    params:
        overrides=lambda w: jcal_run(w).overrides,


use rule run_case as jcal_run_case with:
    input:
        scene=JCAL_SCENE,
    output:
        trace=f"{JCAL_RUN}/trace.csv",
        sidecar=f"{JCAL_RUN}/trace.json",
        metrics=f"{JCAL_RUN}/metrics.json",
    log:
        f"{JCAL_RUN}/run.log",
    benchmark:
        f"{JCAL_ROOT}/{{model}}/benchmarks/{{case}}/{{point}}/{{engine}}/seed{{seed}}.tsv"
    wildcard_constraints:
        **JCAL_CONSTRAINTS,
    priority: 0


rule jcal_calibrate:
    input:
        spec=JCAL["file"] if JCAL else [],
        runs=jcal_traces,
    output:
        record=f"{JCAL_ROOT}/{{model}}/calibration.yaml",
        html=report(
            f"{JCAL_ROOT}/{{model}}/calibration.html",
            caption="../report/joint_calibration.rst",
            category="11. Joint calibration",
            subcategory="{model}",
            labels={"model": "{model}", "figure": "tables"},
        ),
        predictive=report(
            f"{JCAL_ROOT}/{{model}}/predictive.png",
            caption="../report/joint_calibration.rst",
            category="11. Joint calibration",
            subcategory="{model}",
            labels={"model": "{model}", "figure": "predictive intervals"},
        ),
        corners=report(
            [f"{JCAL_ROOT}/{{model}}/corner_{c}.png" for c in JCAL_COLUMNS],
            caption="../report/joint_calibration.rst",
            category="11. Joint calibration",
            subcategory="{model}",
            labels={"model": "{model}", "figure": "posterior"},
        ),
    log:
        f"{JCAL_ROOT}/{{model}}/logs/calibrate.log",
    wildcard_constraints:
        model=JCAL_CONSTRAINTS["model"],
    conda:
        "../envs/damper.yaml"
    script:
        "../scripts/joint_calibration.py"


rule joint_calibration:
    input:
        expand(f"{JCAL_ROOT}/{{model}}/calibration.yaml", model=list(JCAL_STUDY.spec.models) if JCAL_STUDY else []),
