# Stage 1: the cases. Each study x case x seed becomes one resolved, validated scene file
# (materials inlined, overrides and the calibrated value applied), shared by all engines.
# Its inputs are the base scene and the study's calibration; what makes the case differ
# from the base is in `params`, so editing one case reruns only that case.


rule resolve_scene:
    input:
        base=base_scene,
        calibration=calibration_input,
    output:
        SCENE,
    log:
        "logs/resolve_scene/{study}/{case}/seed{seed}.log",
    # cheap, and every engine's runs of the case wait for it: ahead of the runs (priority 10),
    # or Snakemake resolves some seeds last (a default run resolved ceramic seed 2 after
    # 61 min, so its 7-min YADE run started at the end)
    priority: 20
    localrule: True
    conda:
        "../envs/damper.yaml"
    params:
        overrides=case_overrides,
    script:
        "../scripts/resolve_scene.py"
