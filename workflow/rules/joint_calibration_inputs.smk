# Helpers of joint_calibration.smk: the calibration file as loaded (a study,
# studies/protocol.py), its paths and plan, and the input/params functions of its rules.
# No rules here (snakemake --lint).
JCAL = config.get("joint_calibration") or {}
if JCAL:
    # imported only when the calibration is asked for: the inference stack (scipy.stats,
    # ~65 MB resident) would otherwise be in every snakemake process, the one inside each
    # Slurm job too, where it pushed a LIGGGHTS job past its estimated memory
    from damper_analysis.studies import joint_calibration as jcal_lib

JCAL_STUDY = jcal_lib.load_study(locate(JCAL["file"])) if JCAL else None  # studies/protocol.py
JCAL_NAME = JCAL_STUDY.spec.name if JCAL_STUDY else "none"
JCAL_COLUMNS = JCAL_STUDY.columns if JCAL_STUDY else []  # the observed columns, one posterior each
JCAL_ROOT = f"results/joint_calibration/{JCAL_NAME}"
JCAL_PLAN = (
    {
        (r.keys["model"], r.keys["case"], r.keys["point"], str(r.keys["seed"])): r
        for r in JCAL_STUDY.planned_runs([JCAL_STUDY.spec.method.engine])
    }
    if JCAL_STUDY
    else {}
)
JCAL_RUN = f"{JCAL_ROOT}/{{model}}/runs/{{case}}/{{point}}/{{engine}}/seed{{seed}}"
JCAL_SCENE = f"{JCAL_ROOT}/{{model}}/scenes/{{case}}/{{point}}/seed{{seed}}.yaml"
JCAL_CONSTRAINTS = {
    "model": "|".join(JCAL_STUDY.spec.models) if JCAL_STUDY else "(?!)",
    "point": "p[0-9a-f]{10}",
    "seed": r"\d+",
}


def jcal_run(w):
    return JCAL_PLAN[(w.model, w.case, w.point, w.seed)]


def jcal_traces(w):
    """Every first-round run of one model (the calibration's input)."""
    return [
        f"{JCAL_RUN.format(model=m, case=c, point=p, engine=run.engine, seed=s)}/trace.json"
        for (m, c, p, s), run in JCAL_PLAN.items()
        if m == w.model
    ]
