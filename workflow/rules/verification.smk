# Single-contact verification beside the studies: one sphere dropped on the floor of a
# held box, for each restitution in `verification.restitution`, on every engine. The
# achieved restitution (energy lost in the bounce) must equal the scene's.


rule run_verification:
    input:
        scene=locate(VER["scene"]) if VER["enabled"] else [],
    output:
        trace="results/verification/{vcase}/{engine}/trace.csv",
        sidecar="results/verification/{vcase}/{engine}/trace.json",
        metrics="results/verification/{vcase}/{engine}/metrics.json",
    log:
        "results/verification/{vcase}/{engine}/run.log",
    benchmark:
        "results/benchmarks/run_verification/{vcase}/{engine}.tsv"
    conda:
        "../envs/damper.yaml"
    threads: engine_threads
    resources:
        tasks=mpi_tasks,
        cpus_per_task=cpus_per_task,
        mpi=mpi_launcher,
    params:
        overrides=verification_overrides,
        options=engine_options,
        rundir=lambda w, output: os.path.dirname(output.trace),
    script:
        "../scripts/run_case.py"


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
