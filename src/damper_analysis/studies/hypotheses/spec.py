"""The hypothesis study's file and its plan: the sets of assumptions, what each runs, and
which runs each reads (docs of the file: the package docstring, studies/hypotheses/__init__.py).
The file is read by the strict loader and validated (HypothesesSpec, studies/protocol.py)
before a set is built."""

from __future__ import annotations

import itertools
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Annotated, ClassVar, Literal

from pydantic import Field

from damper_analysis.model.names import Name
from damper_analysis.model.scene import SceneError, required
from damper_analysis.model.yamlio import load_mapping
from damper_analysis.results.metrics import DECAY_MEASURES
from damper_analysis.studies.protocol import Run, Spec, StudyProtocol, validate_spec
from damper_analysis.studies.tables import Case, Study, StudyError, case_scene, compose, study_table

MEASURES = DECAY_MEASURES  # decay measure -> its metric (results/metrics.py)
TEST_KINDS = ("order", "faster", "any_faster", "calibrated")


@dataclass(frozen=True)
class Test:
    """One machine check of a hypothesis (see `set_verdicts`)."""

    kind: str
    study: str
    cases: tuple[str, ...] = ()
    measure: str | None = None  # None: the set's measure

    def describe(self) -> str:
        if self.kind == "order":
            return f"{self.study}: the paper's order"
        if self.kind == "faster":
            return f"{self.study}: {self.cases[0]} decays faster than {self.cases[1]}"
        if self.kind == "any_faster":
            return f"{self.study}: some {self.cases[0]}* case decays faster than {self.cases[1]}"
        return f"{self.study}: the fit case's C can match the paper's time"


@dataclass(frozen=True)
class HypothesisSet:
    """One named set of assumptions: the paper's studies as it runs them."""

    name: str
    title: str
    hypothesis: str
    supports: str
    refutes: str
    studies: dict[str, Study]
    tests: tuple[Test, ...] = ()
    measure: str = "fit"
    calibration_from: str | None = None
    shared: dict[tuple[str, str], str] = field(default_factory=dict)  # (study, case) -> owner set
    refused: dict[tuple[str, str], str] = field(default_factory=dict)
    assumptions: dict[str, str] = field(default_factory=dict)
    damping_constant: float | None = None

    def owner(self, study: str, case: str) -> str:
        """The set whose run this case is (itself, unless shared)."""
        return self.shared.get((study, case), self.name)

    def calibration_owner(self) -> str:
        return self.calibration_from or self.name


@dataclass(frozen=True)
class HypothesisStudy(StudyProtocol):
    """The hypothesis study as a study (studies/protocol.py): its file, its sets, the runs
    each set owns and those it reads."""

    path: Path
    sets: dict[str, HypothesisSet]
    seeds: tuple[int, ...]
    engine: str
    confirm: dict
    bootstrap: dict
    assumptions: dict[str, str]
    baseline: str | None = None  # the set of today's assumptions (the headline choice reads it)
    overrides: dict = field(default_factory=dict)  # every run of the study, after the pipeline's
    file: HypothesesSpec | None = None  # the validated study file
    figures: ClassVar[str] = "damper_analysis.studies.figures.hypotheses"

    def planned_runs(self, engines: Iterable[str], extra: dict | None = None) -> list[Run]:
        """Every run the sets own (run_keys) on these engines, its scene's overrides but the
        calibrated C (added when it is resolved: the set's calibration file); `extra` is the
        pipeline config's `overrides`."""
        use = set(engines)
        return [
            Run(
                {"hset": name, "study": st, "case": c, "engine": e, "seed": seed},
                self.set(name).studies[st].base,
                run_overrides(self, name, st, c, seed, extra),
            )
            for name in self.sets
            for st, c, e, seed in self.run_keys(name)
            if e in use
        ]

    def set(self, name: str) -> HypothesisSet:
        if name not in self.sets:
            raise StudyError(f"no set {name!r} in {self.path}; it has: {', '.join(self.sets)}")
        return self.sets[name]

    def engines_of(self, name: str) -> list[str]:
        """Engines a set runs on: the study's engine, and the confirming engine for the
        set named in `confirm`."""
        out = [self.engine]
        if self.confirm.get("set") == name and self.confirm.get("engine") not in (None, self.engine):
            out.append(self.confirm["engine"])
        return out

    def run_engines(self, owner: str, study: str, case: str) -> list[str]:
        """Engines the run (study, case) of set `owner` goes on: the study's engine, and the
        confirming engine if the confirmed set reads this run, as its own or shared from
        `owner` (a set that only reads another's runs differently, e.g. at the knee, is
        confirmed by running those runs on the confirming engine)."""
        name = self.confirm.get("set")
        reader = self.sets.get(name) if name else None
        if reader is not None and study in reader.studies and case in reader.studies[study].cases:
            if reader.owner(study, case) == owner:
                return self.engines_of(reader.name)
        return [self.engine]

    def run_keys(self, name: str) -> list[tuple[str, str, str, int]]:
        """(study, case, engine, seed) of the runs a set owns (shared cases excluded)."""
        s = self.set(name)
        return [
            (study, case, engine, seed)
            for study, st in s.studies.items()
            for case in st.cases
            if s.owner(study, case) == name
            for engine in self.run_engines(name, study, case)
            for seed in self.seeds
        ]

    def reads(self, name: str) -> list[tuple[str, str, str, int, str]]:
        """(study, case, engine, seed, owner) of every run a set's scores read."""
        s = self.set(name)
        out = []
        for study, st in s.studies.items():
            for case in st.cases:
                owner = s.owner(study, case)
                for engine in self.engines_of(name):
                    if engine not in self.run_engines(owner, study, case):
                        continue
                    out += [(study, case, engine, seed, owner) for seed in self.seeds]
        return out

    def calibrations(self) -> list[tuple[str, str]]:
        """(set, study) of every calibration the study runs (sets that refit C)."""
        return [
            (name, study)
            for name, s in self.sets.items()
            if s.calibration_from is None
            for study, st in s.studies.items()
            if st.fit is not None
        ]


# -- the file's model -------------------------------------------------------------------------

Fraction = Annotated[float, Field(gt=0, le=1)]
Measure = Literal["crossing", "fit", "knee"]


class AnchorSpec(Spec):
    """The contact a damping constant is anchored on: two equal spheres (or one on `wall`)."""

    material: str
    diameter: Annotated[float, Field(gt=0)]
    restitution: Fraction
    wall: str | None = None


class SweepSpec(Spec):
    """A restitution x friction sweep of one case (both contact types the same value)."""

    study: str
    case: str
    restitution: list[Fraction]
    friction: list[Annotated[float, Field(ge=0)]]


class TestSpec(Spec):
    """One test of a hypothesis: its kind is the key given (TEST_KINDS)."""

    study: str
    order: Literal["paper"] | None = None
    faster: list[str] | None = None
    any_faster: list[str] | None = None
    calibrated: bool | None = None
    measure: Measure | None = None


class CalibrationFrom(Spec):
    from_: str = Field(alias="from")


class SetSpec(Spec):
    """One set of assumptions (the package docstring)."""

    title: str | None = None
    hypothesis: str = ""
    supports: str = ""
    refutes: str = ""
    studies: list[str] | None = None
    overrides: dict = Field(default_factory=dict)
    study_overrides: dict[str, dict] = Field(default_factory=dict)
    case_overrides: dict[str, dict[str, dict]] = Field(default_factory=dict)
    keep_cases: dict[str, list[str]] = Field(default_factory=dict)
    sweep: SweepSpec | None = None
    shared: dict[str, dict[str, str]] = Field(default_factory=dict)
    share_all: str | None = None
    calibration: Literal["refit"] | CalibrationFrom = "refit"
    tests: list[TestSpec] = Field(default_factory=list)
    measure: Measure | None = None
    assumptions: dict[str, str] = Field(default_factory=dict)
    damping_anchor: AnchorSpec | None = None


class HypothesesSpec(Spec):
    """config/studies/hypotheses.yaml: the paper's case table, the seeds, the engine, the
    sets, and who confirms which (the package docstring)."""

    paper: str
    seeds: list[Annotated[int, Field(ge=0)]] = Field(min_length=1)
    engine: str = "reference"
    measure: Measure = "fit"
    overrides: dict = Field(default_factory=dict)
    sets: dict[Name, SetSpec] = Field(min_length=1)  # a set's name becomes a folder (model/names.py)
    baseline: str | None = None
    confirm: dict[str, str] = Field(default_factory=dict)
    bootstrap: dict[str, int] = Field(default_factory=lambda: {"resamples": 2000, "seed": 0})
    assumptions: dict[str, str] = Field(default_factory=dict)


# -- reading the file ---------------------------------------------------------------------------


def _anchor_constant(anchor: dict) -> float:
    """The damping constant that gives `restitution` to two equal spheres of `material`
    and `diameter` (or one on the wall material `wall`), with the real moduli."""
    from damper_analysis.model.contact_damping import damping_constant_for
    from damper_analysis.model.derived import pair
    from damper_analysis.model.materials import library

    lib = library()
    mat = lib[anchor["material"]]
    r = float(anchor["diameter"]) / 2
    other = lib[anchor["wall"]] if anchor.get("wall") else None
    p = pair("anchor", mat, r, other) if other else pair("anchor", mat, r, mat, r)
    return damping_constant_for(float(anchor["restitution"]), p)


def _sweep_cases(study: Study, spec: dict) -> dict[str, Case]:
    """The cases of a restitution x friction sweep of one case (`spec`: case, restitution,
    friction lists; both contact types get the same value)."""
    template = study.case(spec["case"])
    out = {}
    for e, mu in itertools.product(spec["restitution"], spec["friction"]):
        name = f"{template.name}_e{round(100 * e):02d}_mu{round(100 * mu):02d}"
        extra = {
            "contact.restitution": {"particle_particle": float(e), "particle_wall": float(e)},
            "contact.friction": {"particle_particle": float(mu), "particle_wall": float(mu)},
        }
        out[name] = replace(
            template,
            name=name,
            label=f"{template.label} e={e:g} mu={mu:g}",
            overrides=compose(template.overrides, extra),
        )
    return out


def load_hypotheses(
    path: str | Path, extra: dict | None = None, only: list[str] | None = None, seeds: list[int] | None = None
) -> HypothesisStudy:
    """Read a hypothesis study file; `extra` is the pipeline config's `overrides` (used to
    check which cases the scene model refuses under each set). `only` keeps these sets and
    the sets they read runs or calibrations from (a shorter study; the baseline set is kept
    when it is among them, else the headline choice falls to the first kept set). `seeds`
    replaces the file's packing seeds (a replicate on a second, disjoint sample)."""
    path = Path(path)
    # the strict loader (a key given twice is an error; the sets' text shared by YAML merge
    # keys, `<<: *cn`, may be overridden), its limits, the file named in every error
    raw = load_mapping(path, "hypothesis study", StudyError)
    spec = validate_spec(raw, HypothesesSpec, path, "hypothesis study")
    paper = study_table(path.parent / raw["paper"])
    seeds_ = tuple(int(s) for s in (seeds or raw["seeds"]))
    common = compose(extra, raw.get("overrides"))
    sets: dict[str, HypothesisSet] = {}
    measure = raw.get("measure", "fit")
    for name, spec in raw["sets"].items():
        sets[name] = _load_set(name, {"measure": measure, **spec}, paper.studies, common, path)
    for name, s in sets.items():
        for (study, case), owner in s.shared.items():
            if owner not in sets or study not in sets[owner].studies or case not in sets[owner].studies[study].cases:
                raise StudyError(f"set {name!r} shares {study}/{case} from {owner!r}, which does not run it")
        if s.calibration_from and s.calibration_from not in sets:
            raise StudyError(f"set {name!r} takes its calibration from {s.calibration_from!r}, which is not a set")
    if only:
        sets = _selected(sets, only, path)
        if raw.get("baseline") not in sets:
            raw["baseline"] = next(iter(sets))
        if (raw.get("confirm") or {}).get("set") not in (None, *sets):
            raw["confirm"] = {}
    if raw.get("baseline") and raw["baseline"] not in sets:
        raise StudyError(f"baseline {raw['baseline']!r} is not one of the sets ({', '.join(sets)})")
    confirm = raw.get("confirm") or {}
    if confirm.get("set") and confirm["set"] not in sets:
        raise StudyError(f"confirm.set {confirm['set']!r} is not one of the sets ({', '.join(sets)})")
    return HypothesisStudy(
        path=path,
        sets=sets,
        seeds=seeds_,
        engine=raw.get("engine", "reference"),
        confirm=confirm,
        bootstrap=raw.get("bootstrap") or {"resamples": 2000, "seed": 0},
        assumptions=raw.get("assumptions") or {},
        baseline=raw.get("baseline"),
        overrides=raw.get("overrides") or {},
        file=spec,
    )


def _selected(sets: dict[str, HypothesisSet], only: list[str], path: Path) -> dict[str, HypothesisSet]:
    """The named sets and, transitively, the sets whose runs or calibration they read."""
    unknown = [n for n in only if n not in sets]
    if unknown:
        raise StudyError(f"hypotheses.sets: {', '.join(map(repr, unknown))} not in {path} (sets: {', '.join(sets)})")
    keep: set[str] = set()
    todo = list(only)
    while todo:
        name = todo.pop()
        if name in keep:
            continue
        keep.add(name)
        s = sets[name]
        todo += [*s.shared.values(), *([s.calibration_from] if s.calibration_from else [])]
    return {n: s for n, s in sets.items() if n in keep}


def _load_set(name: str, spec: dict, paper: dict[str, Study], extra: dict, path: Path) -> HypothesisSet:
    where = f"set {name!r} in {path}"
    wanted = spec.get("studies") or list(paper)
    unknown = [s for s in wanted if s not in paper]
    if unknown:
        raise StudyError(f"{where}: studies {unknown} are not in the paper's table ({', '.join(paper)})")
    common = dict(spec.get("overrides") or {})
    c_n = None
    if spec.get("damping_anchor"):
        c_n = _anchor_constant(spec["damping_anchor"])
        common = compose(common, {"contact.restitution": None, "contact.damping_constant": c_n})
    studies, refused = {}, {}
    for sname in wanted:
        st = paper[sname]
        cases = dict(st.cases)
        keep = (spec.get("keep_cases") or {}).get(sname)
        if keep is not None:
            cases = {c: cases[c] for c in keep}
        sweep = spec.get("sweep")
        if sweep and sweep.get("study") == sname:
            cases.update(_sweep_cases(st, sweep))
        per_study = (spec.get("study_overrides") or {}).get(sname)
        per_case = (spec.get("case_overrides") or {}).get(sname) or {}
        out = {}
        for cname, case in cases.items():
            ov = compose(case.overrides, common, per_study, per_case.get(cname))
            try:
                case_scene(st.base, compose(extra, ov))
            except SceneError as err:
                refused[(sname, cname)] = str(err).split("\n", 1)[-1].strip()
                continue
            out[cname] = replace(case, overrides=ov)
        if st.fit is not None and st.fit not in out:
            raise StudyError(f"{where}: the fit case {sname}/{st.fit} is refused: {refused.get((sname, st.fit))}")
        studies[sname] = replace(st, cases=out)
    shared = {(s, c): owner for s, cases in (spec.get("shared") or {}).items() for c, owner in cases.items()}
    if spec.get("share_all"):  # every run is another set's very scene (e.g. a new reading of it)
        shared.update({(s, c): spec["share_all"] for s, st in studies.items() for c in st.cases})
    cal = spec.get("calibration") or "refit"
    tests = []
    for t in spec.get("tests") or []:
        kind = next((k for k in TEST_KINDS if k in t), None)
        if kind is None:
            raise StudyError(f"{where}: test {t} has none of {', '.join(TEST_KINDS)}")
        value = t[kind]
        names = tuple(value) if isinstance(value, list) else ()
        tests.append(Test(kind=kind, study=t["study"], cases=names, measure=t.get("measure")))
    measure = spec.get("measure", "fit")
    if measure not in MEASURES:
        raise StudyError(f"{where}: measure {measure!r} unknown; allowed: {', '.join(MEASURES)}")
    return HypothesisSet(
        name=name,
        title=spec.get("title", name),
        hypothesis=spec.get("hypothesis", ""),
        supports=spec.get("supports", ""),
        refutes=spec.get("refutes", ""),
        studies=studies,
        tests=tuple(tests),
        measure=measure,
        calibration_from=cal["from"] if isinstance(cal, dict) else None,
        shared=shared,
        refused=refused,
        assumptions=spec.get("assumptions") or {},
        damping_constant=c_n,
    )


# -- what a run is --------------------------------------------------------------------------------


def run_overrides(hs: HypothesisStudy, name: str, study: str, case: str, seed: int, extra: dict | None) -> dict:
    """Every override of one run's scene but the calibrated C (added by the resolve step):
    the pipeline's (`extra`), the study file's, the case's under the set, the seed."""
    c = hs.set(name).studies[study].case(case)
    return compose(extra, hs.overrides, c.overrides, {"particles.seed": int(seed)})


def fit_overrides(hs: HypothesisStudy, name: str, study: str, extra: dict | None) -> dict:
    st = hs.set(name).studies[study]
    return compose(extra, hs.overrides, st.cases[required(st.fit, f"study {study!r} fit")].overrides)
