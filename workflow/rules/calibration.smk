# Calibration: the ONE assumed parameter `calibration.parameter` is fitted per study with
# the fast reference solver (a 1-D bracketing search over `calibration.bracket`, mean over
# `calibration.seeds`) so that the study's `fit` case matches the paper's simulated decay
# time. Every case of the study then uses the fitted value; all but the fit case are
# predictions. The trial runs are kept in results/calibration/{study}/.


rule calibrate:
    input:
        base=base_scene,
    output:
        "results/calibration/{study}.yaml",
    log:
        "logs/calibrate/{study}.log",
    benchmark:
        "results/benchmarks/calibrate/{study}.tsv"
    # every run of a study waits for its calibration: start them first (without this, the
    # size study's started 33 min into a default run, behind verification runs)
    priority: 50
    conda:
        "../envs/damper.yaml"
    resources:
        runtime=calibration_runtime,
        mem_mb=calibration_mem_mb,
    params:
        overrides=fit_overrides,
        case=lambda w: STUDIES[w.study].fit,
        target=lambda w: STUDIES[w.study].target,
        parameter=CAL.get("parameter"),
        bracket=CAL.get("bracket"),
        seeds=CAL.get("seeds"),
        tolerance=CAL.get("tolerance"),
        max_evaluations=CAL.get("max_evaluations"),
        duration_factor=CAL.get("duration_factor"),
        engine=CAL.get("engine"),
        threshold=config["metrics"]["threshold"],
        measure=config["metrics"].get("measure"),
        workdir=lambda w, output: os.path.splitext(output[0])[0],
    script:
        "../scripts/calibrate.py"
