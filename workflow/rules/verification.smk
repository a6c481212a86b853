# Single-contact verification beside the studies: one sphere dropped on the floor of a
# held box, for each restitution in `verification.restitution`, on every engine, and the
# oblique impacts (studies/oblique.py). The achieved restitution (energy lost in the
# bounce) must equal the scene's. Each case's scene is resolved once (resolve_verification)
# and run by the one run rule (run.smk).


use rule resolve_scene as resolve_verification with:
    input:
        base=locate(VER["scene"]) if VER["enabled"] else [],
        calibration=[],
    output:
        "results/verification/{vcase}/scene.yaml",
    log:
        "logs/resolve_scene/verification/{vcase}.log",
    params:
        overrides=lambda w: verification_overrides(w.vcase),


use rule run_case as run_verification with:
    input:
        scene=rules.resolve_verification.output[0],
    output:
        trace="results/verification/{vcase}/{engine}/trace.csv",
        sidecar="results/verification/{vcase}/{engine}/trace.json",
        metrics="results/verification/{vcase}/{engine}/metrics.json",
    log:
        "results/verification/{vcase}/{engine}/run.log",
    benchmark:
        "results/benchmarks/run_verification/{vcase}/{engine}.tsv"
    priority: 0


rule verification_table:
    input:
        traces=verification_runs("trace"),
        sidecars=verification_runs("sidecar"),
    output:
        table=report(
            "results/verification.csv",
            caption="../report/verification.rst",
            category="5. Verification",
        ),
        plot=report(
            "results/plots/verification.png",
            caption="../report/verification.rst",
            category="5. Verification",
        ),
    log:
        "logs/verification_table.log",
    conda:
        "../envs/damper.yaml"
    params:
        cases=VCASES,
        engines=ENGINES,
        tolerance=VER.get("tolerance"),
    script:
        "../scripts/verification_table.py"


rule oblique_table:
    input:
        traces=oblique_runs("trace"),
        sidecars=oblique_runs("sidecar"),
    output:
        table=report(
            "results/verification_oblique.csv",
            caption="../report/verification_oblique.rst",
            category="5. Verification",
        ),
    log:
        "logs/oblique_table.log",
    conda:
        "../envs/damper.yaml"
    params:
        cases=lambda w: {name: [i.angle, i.friction, i.speed, i.target] for name, i in OCASES.items()},
        engines=ENGINES,
        reference=REFERENCE,
        restitution=(OBL or {}).get("restitution"),
        gross_tolerance=(OBL or {}).get("gross_tolerance"),
        partial_tolerance=(OBL or {}).get("partial_tolerance"),
    script:
        "../scripts/oblique_table.py"
