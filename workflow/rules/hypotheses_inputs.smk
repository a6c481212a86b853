# Helpers of hypotheses.smk: the hypothesis study as loaded from its set file, its paths,
# and the input/params functions of its rules. No rules here (snakemake --lint).
import dataclasses

from damper_analysis.studies import hypotheses as hypotheses_lib
from damper_analysis.results.metrics import sensitivity_thresholds

HYP = config.get("hypotheses") or {}
HYP_STUDY = (
    hypotheses_lib.load_hypotheses(locate(HYP["study"]), OVERRIDES, HYP.get("sets"), HYP.get("seeds"))
    if HYP.get("study")
    else None
)
if HYP_STUDY and HYP_STUDY.confirm.get("set") and HYP_STUDY.confirm.get("engine") not in ENGINES:
    # the confirming engine is not run here (not in `engines`, or left out as unavailable)
    warnings.warn(f"hypotheses: confirm.engine {HYP_STUDY.confirm['engine']!r} is not run; no confirmation")
    HYP_STUDY = dataclasses.replace(HYP_STUDY, confirm={})
HYP_SETS = list(HYP_STUDY.sets) if HYP_STUDY else []
HYP_SCENE = "results/hypotheses/scenes/{hset}/{study}/{case}/seed{seed}.yaml"
HYP_RUN = "results/hypotheses/runs/{hset}/{study}/{case}/{engine}/seed{seed}"
HYP_CAL = "results/hypotheses/calibration/{hset}/{study}.yaml"
HYP_ENGINES = sorted({e for s in HYP_SETS for e in HYP_STUDY.engines_of(s)}) if HYP_STUDY else []


def hyp_base(wildcards):
    return workdir_path(HYP_STUDY.set(wildcards.hset).studies[wildcards.study].base)


def hyp_calibration_file(wildcards):
    s = HYP_STUDY.set(wildcards.hset)
    st = s.studies[wildcards.study]
    if not CAL["enabled"] or st.fit is None:
        return []
    return HYP_CAL.format(hset=s.calibration_owner(), study=wildcards.study)


def hyp_fit_scene(wildcards, input):
    """The fit case as the calibration's trials run it (cut at duration_factor x target)."""
    st = HYP_STUDY.set(wildcards.hset).studies[wildcards.study]
    overrides = hypotheses_lib.fit_overrides(HYP_STUDY, wildcards.hset, wildcards.study, OVERRIDES)
    if CAL.get("duration_factor"):
        overrides = calibration_lib.capped_duration(input.base, overrides, CAL["duration_factor"] * st.target)
    return study_tables.case_scene(input.base, overrides)


def hyp_traces(name, filename):
    """A file of every run a set reads (its own and the shared ones), in HYP_STUDY.reads order."""
    return [
        f"{HYP_RUN}/{filename}".format(hset=owner, study=st, case=c, engine=e, seed=seed)
        for st, c, e, seed, owner in HYP_STUDY.reads(name)
    ]


def hyp_scenes(name):
    return [
        HYP_SCENE.format(hset=owner, study=st, case=c, seed=seed) for st, c, e, seed, owner in HYP_STUDY.reads(name)
    ]


def hyp_set_info(name):
    """What the tables need of a set, as plain data."""
    s = HYP_STUDY.set(name)
    return {
        "reads": [list(r) for r in HYP_STUDY.reads(name)],
        "measure": s.measure,
        "calibration_owner": s.calibration_owner(),
    }


def hypothesis_outputs():
    if not HYP_STUDY:
        return []
    return [
        "results/hypotheses/runs.csv",
        "results/hypotheses/cases.csv",
        "results/hypotheses/scores.csv",
        "results/hypotheses/verdicts.csv",
        "results/hypotheses/thresholds.csv",
        "results/hypotheses/headline.yaml",
        "results/hypotheses/table.html",
        "results/plots/hypotheses.png",
        *(["results/plots/hypotheses_envelopes.png"] if HYP_STUDY.baseline else []),
    ]
