# Config and input functions of the pipeline: config validation (the schema, then the
# cross-checks of damper_analysis.studies.pipeline), the expansion of study x case x engine
# x seed, and the input/params functions the rules use. No rules here; cluster resources
# are in resources.smk.
import dataclasses
import os
import warnings
from pathlib import Path

import yaml
from snakemake.utils import validate

import pandas as pd

from damper_analysis.studies import oblique, pipeline, plan
from damper_analysis.studies import seeds as study_seeds
from damper_analysis.studies import tables as study_tables
from damper_analysis.engines import get_engine
from damper_analysis.model.yamlio import load_yaml

# Snakemake reads its config files with a loader that keeps the last of a key given twice:
# each is read strictly first (model/yamlio.py: duplicate keys, limits, the file named).
for _configfile in workflow.configfiles:
    load_yaml(_configfile, "config file")
validate(config, schema="../schemas/config.schema.yaml")

REPO = Path(workflow.basedir)


def locate(path):
    """A config path: as given if it exists from the working directory, else from the
    repository (so `snakemake --directory elsewhere` finds config/scenes/*)."""
    if os.path.exists(path):
        return os.path.normpath(path)
    candidate = REPO / path
    if candidate.exists():
        return str(candidate)
    raise ValueError(f"config names {path!r}, which exists neither in {os.getcwd()} nor in {REPO}")


def workdir_path(path):
    """A path relative to the working directory when it lies inside it (tidy job lists)."""
    path = os.path.abspath(path)
    here = os.getcwd()
    return os.path.relpath(path, here) if path.startswith(here + os.sep) else path


def load_studies(paths):
    files = [locate(p) for p in paths]
    for f in files:
        validate(load_yaml(f, "study file"), schema="../schemas/study.schema.yaml")
    return study_tables.merge_tables(files)


def available(engine):
    """Whether the engine can run here: its adapter imports and its program is installed."""
    try:
        installed = get_engine(engine).installed()
    except Exception as err:  # an adapter that cannot be imported
        warnings.warn(f"engine {engine} left out: {err}")
        return False
    if not installed:
        warnings.warn(f"engine {engine} left out: its program is not installed")
    return installed


def enabled_engines():
    engines = list(config["engines"])
    if config.get("skip_unavailable_engines", False):
        engines = [e for e in engines if available(e)]
    return engines


def seed_plan():
    """The seeds of every case when config `seeds` is a plan (studies/seeds.py: from the
    interval a question needs and a pilot's spread), else None (a list: every case)."""
    spec = config["seeds"]
    if not isinstance(spec, dict):
        return None
    plan = study_seeds.SeedPlan.from_config({**spec, "pilot": locate(spec["pilot"])})
    cases = [(s, c) for s, study in STUDIES.items() for c in study.cases]
    pilot = pd.read_csv(plan.pilot)
    return study_seeds.planned_seeds(plan, pilot, cases)


STUDIES = load_studies(config["studies"])  # the paper's studies: Table 2, figures, calibration
ENGINES = enabled_engines()
# The accuracy study (accuracy.smk) runs through the same rules on its own engines and
# seeds, without the config's `overrides` (its cases ARE the numerical settings).
ACC = config.get("accuracy") or {"enabled": False}
ACC_STUDIES = load_studies([ACC["study"]]) if ACC.get("study") else {}
ACC_ENGINES = [e for e in ACC.get("engines", []) if not config.get("skip_unavailable_engines") or available(e)]
pipeline.check_config(config, ENGINES, STUDIES, ACC_STUDIES)
RUN_STUDIES = {**STUDIES, **ACC_STUDIES}  # every study whose cases the run rules expand
SEED_PLAN = seed_plan()  # None, or (study, case) -> its seeds (config `seeds` as a plan)
SEEDS = (
    sorted({seed for seeds in SEED_PLAN.values() for seed in seeds})
    if SEED_PLAN is not None
    else [int(s) for s in config["seeds"]]
)
CAL = config["calibration"]
VER = config["verification"]
OVERRIDES = config.get("overrides") or {}
REFERENCE = config["crosscheck"]["reference"]
# Verification cases (studies/plan.py): `e0.7` the single drop with restitution 0.7; the
# oblique impacts `a70f0.3` (70 degrees, mu 0.3, on the wall), `a70f0` (without friction),
# `s70f0.3` (on a sphere).
VCASES = plan.restitution_cases(VER.get("restitution", [])) if VER["enabled"] else {}
OBL = VER.get("oblique") if VER["enabled"] else None
OCASES = plan.oblique_cases(OBL)
# The seeds x engines of the paper's studies and of the accuracy study (its own block)
MATRIX = plan.Matrix(tuple(ENGINES), tuple(SEEDS), dict(config.get("engine_seeds") or {}))
ACC_MATRICES = {s: plan.Matrix.of(ACC_ENGINES, ACC, s) for s in ACC_STUDIES} if ACC.get("seeds") else {}


def oblique_overrides(vcase):
    """The single-drop scene's overrides of an oblique case (sphere radius from the scene)."""
    scene = study_tables.case_scene(locate(VER["scene"]))
    (group,) = scene.particles.groups
    return oblique.case_overrides(OCASES[vcase], float(OBL["restitution"]), group.diameter / 2)


def case_checks():
    """Every case the config can run, on the engines it runs on (plan.check_cases): the
    seed does not change what is checked; a calibrated study is checked with the top of
    the calibration bracket in place of the fitted value."""
    for sname, study in RUN_STUDIES.items():
        extra = {} if sname in ACC_STUDIES else OVERRIDES
        fitted = {CAL["parameter"]: CAL["bracket"][1]} if calibrated(sname) else None
        engines = engines_of(sname)
        if not engines:
            continue
        for cname, case in study.cases.items():
            runs_it = tuple(e for e in engines if seeds_of(e, sname, cname))  # accuracy.engine_cases
            if not runs_it:
                continue
            seed = seeds_of(runs_it[0], sname, cname)[0]
            overrides = study_tables.case_overrides(case, seed, extra, fitted)
            yield plan.CaseCheck(f"study {sname!r}, case {cname!r}", study.base, overrides, runs_it)
    for vcase in [*VCASES, *OCASES]:
        label = f"verification case {vcase}"
        yield plan.CaseCheck(label, locate(VER["scene"]), verification_overrides(vcase), tuple(ENGINES))


wildcard_constraints:
    study="|".join(RUN_STUDIES),
    engine="|".join(dict.fromkeys(ENGINES + ACC_ENGINES)),
    seed=r"\d+",
    case=r"[A-Za-z0-9_]+",
    vcase=r"e[0-9.]+|[as][0-9.]+f[0-9.]+",


# Paths -----------------------------------------------------------------------------------
RUN = "results/runs/{study}/{case}/{engine}/seed{seed}"
SCENE = "results/scenes/{study}/{case}/seed{seed}.yaml"


def matrix_of(study):
    """The seeds x engines a study runs on (plan.Matrix; a case's own seeds under a seed plan)."""
    if study in ACC_STUDIES:
        return ACC_MATRICES.get(study)
    if SEED_PLAN is None or study not in STUDIES:
        return MATRIX
    return dataclasses.replace(MATRIX, case_seeds={c: tuple(SEED_PLAN[(study, c)]) for c in STUDIES[study].cases})


def seeds_of(engine, study=None, case=None):
    """The seeds an engine runs in a study (a case's own under a seed plan): all, or the
    first `engine_seeds[engine]`."""
    return list(matrix_of(study).seeds_of(engine, case))


def engines_of(study):
    return list(matrix_of(study).engines) if matrix_of(study) else []


def run_keys(study):
    """(case, engine, seed) of every run of a study."""
    return matrix_of(study).runs(RUN_STUDIES[study].cases)


def runs_of(study, output):
    """An output of rule run_case (e.g. "trace") for every run of a study (all cases,
    engines, seeds), in run_keys order."""
    pattern = getattr(rules.run_case.output, output)
    return [pattern.format(study=study, case=c, engine=e, seed=seed) for c, e, seed in run_keys(study)]


def scenes_of(study):
    pattern = rules.resolve_scene.output[0]
    pairs = dict.fromkeys((c, seed) for c, _, seed in run_keys(study))
    return [pattern.format(study=study, case=c, seed=seed) for c, seed in pairs]


def calibrated(study):
    return CAL["enabled"] and study in STUDIES and STUDIES[study].fit is not None


def calibration_files():
    return [rules.calibrate.output[0].format(study=s) for s in STUDIES if calibrated(s)]


def accuracy_case(key):
    """[study, case] of accuracy.converged, paper_case or default_case ([None, None] if unset)."""
    value = ACC.get(key)
    return value.split("/", 1) if value else [None, None]


def accuracy_benchmarks():
    """The benchmark file (CPU and wall-clock) of every run of the accuracy study."""
    pattern = rules.run_case.benchmark
    return [pattern.format(study=s, case=c, engine=e, seed=seed) for s in ACC_STUDIES for c, e, seed in run_keys(s)]


def det_scene_source(wildcards):
    """The resolved scene of a deterministic setting's source case at the seed (DET:
    accuracy.smk's plan of the comparison)."""
    study, case, _ = DET.source(wildcards.dstudy, wildcards.dcase)
    return SCENE.format(study=study, case=case, seed=wildcards.seed)


def det_options(wildcards):
    """A deterministic run's engine options: the pipeline's, then its variant's."""
    return {**engine_options(wildcards), **DET.variants(wildcards.engine).get(wildcards.variant, {})}


def verification_runs(output):
    """An output of rule run_verification (e.g. "trace") for every case and engine."""
    pattern = getattr(rules.run_verification.output, output)
    return [pattern.format(vcase=v, engine=e) for v in VCASES for e in ENGINES]


def oblique_runs(output):
    """An output of rule run_verification for every oblique case and engine."""
    pattern = getattr(rules.run_verification.output, output)
    return [pattern.format(vcase=v, engine=e) for v in OCASES for e in ENGINES]


# Input and params functions ---------------------------------------------------------------
def base_scene(wildcards):
    return workdir_path(RUN_STUDIES[wildcards.study].base)


def calibration_input(wildcards):
    return rules.calibrate.output[0].format(study=wildcards.study) if calibrated(wildcards.study) else []


def case_overrides(wildcards):
    """Everything that makes this case at this seed differ from the base scene, as params:
    editing one case in a study file changes only that case's params (and reruns it)."""
    case = RUN_STUDIES[wildcards.study].case(wildcards.case)
    extra = {} if wildcards.study in ACC_STUDIES else OVERRIDES
    return study_tables.case_overrides(case, int(wildcards.seed), extra)


def fit_overrides(wildcards):
    """The fit case's overrides without a seed (the calibration sets its own seeds)."""
    s = STUDIES[wildcards.study]
    return study_tables.compose(OVERRIDES, s.cases[s.fit].overrides)


def engine_options(wildcards):
    return dict((config.get("engine_options") or {}).get(wildcards.engine) or {})


def engine_threads(wildcards):
    """Cores a run occupies with its options (Engine.cores: LIGGGHTS' ranks, YADE's threads)."""
    return get_engine(wildcards.engine).cores(engine_options(wildcards))


def native_overlap(engine):
    """Whether the engine's traces always hold max_overlap_ratio (Capabilities.native_overlap)."""
    return get_engine(engine).capabilities.native_overlap


def mpi_tasks(wildcards):
    """MPI processes of a run (Engine.ranks: 1 unless the engine runs under mpirun)."""
    return get_engine(wildcards.engine).ranks(engine_options(wildcards))


def cpus_per_task(wildcards):
    """Slurm's cpus per task: one per MPI rank, else the job's threads."""
    return 1 if mpi_tasks(wildcards) > 1 else engine_threads(wildcards)


def mpi_launcher(wildcards):
    """The slurm executor's `mpi` resource: set only for a multi-rank LIGGGHTS run (the
    adapter itself starts `mpirun -np N`, which takes the tasks slurm allocated)."""
    return "mpirun" if mpi_tasks(wildcards) > 1 else ""


def verification_overrides(vcase):
    """The single-drop scene's overrides of a verification case (a drop or an oblique impact)."""
    if vcase in OCASES:
        return oblique_overrides(vcase)
    return plan.restitution_overrides(VCASES[vcase])


def study_info():
    """Labels, paper values and roles of every case, as plain data for params."""
    out = {}
    for name, s in STUDIES.items():
        out[name] = {
            "title": s.title,
            "variable": s.variable,
            "fit": s.fit if CAL["enabled"] else None,
            "cases": {
                c.name: {
                    "label": c.label,
                    "paper_simulated": c.paper_simulated,
                    "paper_measured": c.paper_measured,
                    "role": s.role(c.name) if CAL["enabled"] and s.fit else "predicted",
                }
                for c in s.cases.values()
            },
        }
    return out


def final_outputs():
    """The targets of `all`: the summary, Table 2, the figures of the report, and the
    calibration, verification and accuracy tables when they are enabled."""
    out = [*rules.summary.output, rules.crosscheck.output.agreement, *rules.plot_summary.output]
    if SEED_PLAN is not None:
        out.append(rules.seed_plan.output[0])
    out += expand(rules.plot_decay.output[0], study=STUDIES)
    out += expand(rules.plot_damping.output[0], study=STUDIES)  # docs/results/forced/
    out += expand(rules.plot_energy_budget.output[0], study=STUDIES)
    out += [*rules.threshold_table.output]
    if CAL["enabled"] and calibration_files():
        out += [*rules.calibration_table.output]
    if VCASES:
        out += [*rules.verification_table.output]
    if OCASES:
        out += [*rules.oblique_table.output]
    if ACC.get("enabled"):
        out += [*rules.accuracy_table.output, *(rules.accuracy_deterministic.output if DET else [])]
    return out


# Every case checked now, before any job starts (plan.check_cases), once every input
# function it needs is defined
plan.check_cases(case_checks(), config.get("engine_options") or {})
