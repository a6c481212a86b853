"""The hypothesis study: the paper's studies under named sets of assumptions, scored
against the paper's trends, each hypothesis judged by criteria stated before the runs.

A study file (config/studies/hypotheses.yaml) names the paper's case table, the packing
seeds (shared by every case of a study), the engine, and the *sets*. A set is the paper's
studies with some assumptions changed (scene overrides for every case, per study or per
case; a damping constant anchored on a named contact; a sweep of one case's contact
parameters; a reading of the decay time), a hypothesis in words with what would support
and what would refute it, and `tests`: the same criteria as machine checks, applied to the
runs by `verdicts`. Every set refits the box damper C on each study's fit case (as the
paper studies do), unless it takes another set's fit (`calibration: {from: set}`) because
its fit case is that set's very scene, and reads another set's runs of the same scenes
(`shared`, or `share_all` for a set that only reads them differently) instead of running
them again.

Overrides of a case, later wins: the pipeline config's `overrides`, the paper study's and
case's, the set's (all studies), the set's per study, the set's per case, the packing seed,
the calibrated C. A case the scene model refuses under a set (e.g. a damping constant
beyond the no-rebound limit) is left out of that set, with the message kept (`refused`).

Scores per set x study x measure (decay_time measures: crossing, fit, knee); no order,
tau or p_order where a case has a seed without a value (it did not decay: `not_decayed`):
- kendall_tau of the order of the seed means against the paper's simulated order;
- p_order: the fraction of bootstrap resamples of the packing seeds (drawn jointly for all
  cases of a study: the seeds are shared) whose order of means is the paper's full order;
- rms_log: the RMS over the non-fitted cases of log(T / T_fit) - log(P / P_fit), T ours, P
  the paper's simulated times, _fit the study's fit case: the shape of the trend, free of
  the overall time scale C sets.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, cast

import numpy as np
import pandas as pd
import yaml

from damper_analysis.model.scene import SceneError, required
from damper_analysis.results.metrics import DECAY_MEASURES
from damper_analysis.studies.crosscheck import kendall_tau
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
class HypothesisStudy:
    path: Path
    sets: dict[str, HypothesisSet]
    seeds: tuple[int, ...]
    engine: str
    confirm: dict
    bootstrap: dict
    assumptions: dict[str, str]
    baseline: str | None = None  # the set of today's assumptions (the headline choice reads it)
    overrides: dict = field(default_factory=dict)  # every run of the study, after the pipeline's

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
    try:
        raw = yaml.safe_load(path.read_text())
    except OSError as err:
        raise StudyError(f"cannot read hypothesis study {path}: {err.strerror}") from None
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


# -- scores -----------------------------------------------------------------------------------------


def _values(runs: pd.DataFrame, column: str) -> pd.DataFrame:
    """cases x seeds table of one measure, every case and seed of `runs` kept (NaN where a
    run has no value; a pivot_table would drop a case or seed without any, and the case
    that never decayed would vanish from the order instead of censoring it)."""
    cases, seeds = list(dict.fromkeys(runs["case"])), sorted(set(runs["seed"]))
    first = runs.groupby(["case", "seed"], sort=False)[column].first()
    return first.unstack("seed").reindex(index=cases, columns=seeds)


def _order(means: pd.Series) -> list[str]:
    return sorted(means.index, key=lambda c: means[c] if math.isfinite(means[c]) else math.inf)


def score(runs: pd.DataFrame, study: Study, measure: str, resamples: int = 2000, seed: int = 0) -> dict:
    """The scores of one set's study on one engine (module docstring); `runs` has one row
    per run with columns case, seed and the measures' columns."""
    col = MEASURES[measure]
    table = _values(runs, col)
    cases = [c for c in study.cases if c in table.index]
    table = table.loc[cases]
    means = table.mean(axis=1, skipna=False)
    paper = {c: required(study.cases[c].paper_simulated, f"{study.name}/{c} paper.simulated") for c in cases}
    paper_order = sorted(cases, key=paper.__getitem__)
    order = _order(means)
    rng = np.random.default_rng(seed)
    values = table.to_numpy(dtype=float)
    n = values.shape[1]
    hits = 0
    taus = []
    for _ in range(resamples):
        pick = rng.integers(0, n, size=n)
        m = pd.Series(values[:, pick].mean(axis=1), index=cases)
        o = _order(m)
        hits += o == paper_order
        taus.append(kendall_tau(o, paper_order))
    fit = study.fit if study.fit in cases else None
    rms = math.nan
    if fit is not None and math.isfinite(means[fit]):
        d = [
            math.log(means[c] / means[fit]) - math.log(paper[c] / paper[fit])
            for c in cases
            if c != fit and math.isfinite(means[c]) and means[c] > 0
        ]
        rms = math.sqrt(sum(x * x for x in d) / len(d)) if d else math.nan
    spread = (table.std(axis=1, ddof=1) / table.mean(axis=1)).to_numpy(dtype=float)
    # censoring: a case with a seed that did not decay has no mean, so no order is read
    # (sorting it last would put a slow case where the listing or the others leave it)
    missing = [c for c in cases if not math.isfinite(means[c])]
    return {
        "measure": measure,
        "order": None if missing else " < ".join(order),
        "paper_order": " < ".join(paper_order),
        "kendall_tau": math.nan if missing else kendall_tau(order, paper_order),
        "tau_bootstrap_mean": math.nan if missing else (float(np.mean(taus)) if taus else math.nan),
        "p_order": math.nan if missing else (hits / resamples if resamples else math.nan),
        "not_decayed": " ".join(missing) or None,
        "rms_log": rms,
        "n_cases": len(cases),
        "n_seeds": n,
        "all_finite": bool(np.all(np.isfinite(values))),
        "spread_median": float(np.nanmedian(spread)) if len(spread) else math.nan,
    }


def case_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Mean, standard deviation and relative spread over seeds of every measure, per
    set x study x case x engine."""
    rows = []
    keys = ["set", "study", "case", "engine"]
    for key, g in runs.groupby(keys, sort=False):
        row: dict[str, Any] = dict(zip(keys, key))
        row["n_seeds"] = len(g)
        for m, col in MEASURES.items():
            v = g[col].to_numpy(dtype=float)
            ok = v[np.isfinite(v)]
            row[f"{m}_mean"] = float(ok.mean()) if len(ok) == len(v) and len(v) else math.nan
            row[f"{m}_std"] = float(ok.std(ddof=1)) if len(ok) > 1 else math.nan
            row[f"{m}_spread"] = row[f"{m}_std"] / row[f"{m}_mean"] if row[f"{m}_mean"] else math.nan
        for col in (
            "knee_amplitude",
            "tail_rate",
            "active_rate",
            "friction_rate",
            "active_fraction",
            "knee_reference_amplitude",
            "tail_rate_damper",
            "parameter_value",
        ):
            if col in g:
                row[col] = float(g[col].mean())
        row["dominant_regime"] = (
            ("active" if row.get("active_fraction", math.nan) > 0.5 else "tail")
            if math.isfinite(row.get("active_fraction", math.nan))
            else None
        )
        rows.append(row)
    return pd.DataFrame(rows)


def scores_table(hs: HypothesisStudy, runs: pd.DataFrame) -> pd.DataFrame:
    """One row per set x study x engine x measure."""
    rows = []
    b = hs.bootstrap
    for (name, study, engine), g in runs.groupby(["set", "study", "engine"], sort=False):
        name, study = cast(str, name), cast(str, study)  # groupby keys are typed Hashable
        st = hs.set(name).studies[study]
        for measure in MEASURES:
            rows.append(
                {
                    "set": name,
                    "study": study,
                    "engine": engine,
                    "headline": measure == hs.set(name).measure,
                    **score(g, st, measure, int(b.get("resamples", 2000)), int(b.get("seed", 0))),
                }
            )
    return pd.DataFrame(rows)


# -- verdicts ---------------------------------------------------------------------------------------
#
# A comparison "T_a < T_b" is the paired t-test of the seed-paired differences T_a - T_b
# (results.statistics.paired_interval, 95 % paired t-CI); its p-values are Holm-corrected
# across the family of every comparison of one set on one engine and one measure, and a
# comparison is resolved when its corrected p is below ALPHA. A study whose calibration did
# not converge (not even within 2 standard errors of its seed mean) is not scored: its
# trend tests read cases at a C that does not reproduce the fit case. The tests are applied
# on the set's own measure and on the headline measure (the crossing), side by side.

ALPHA = 0.05
HEADLINE = "crossing"


@dataclass
class Comparison:
    a: str
    b: str
    estimate: float = math.nan
    interval: str = "no paired values"
    p: float = math.nan
    p_holm: float = math.nan

    @property
    def state(self) -> str:
        if not math.isfinite(self.p_holm) or self.p_holm >= ALPHA:
            return "not resolved"
        return "supported" if self.estimate < 0 else "refuted"

    def text(self) -> str:
        if not math.isfinite(self.p):
            return f"T({self.a}) - T({self.b}): {self.interval}"
        return f"T({self.a}) - T({self.b}) = {self.interval}, Holm p {self.p_holm:.2g}"


def paired_difference(runs: pd.DataFrame, col: str, a: str, b: str) -> tuple[float, float, int]:
    """(mean of T_a - T_b over the seeds both have, its standard error, n)."""
    t = _values(runs, col)
    if a not in t.index or b not in t.index:
        return math.nan, math.nan, 0
    d = (t.loc[a] - t.loc[b]).to_numpy(dtype=float)
    d = d[np.isfinite(d)]
    if len(d) < 2:
        return (float(d.mean()) if len(d) else math.nan), math.nan, len(d)
    return float(d.mean()), float(d.std(ddof=1) / math.sqrt(len(d))), len(d)


def compare(runs: pd.DataFrame, col: str, a: str, b: str) -> Comparison:
    """The paired t-test of T_a - T_b over the seeds both cases have (uncorrected p)."""
    from damper_analysis.results.statistics import p_value, paired_interval

    t = _values(runs, col)
    c = Comparison(a, b)
    if a not in t.index or b not in t.index:
        return c
    pair = pd.concat([t.loc[a], t.loc[b]], axis=1).dropna()
    if len(pair) < 2:
        c.interval = f"{len(pair)} seeds with both values (a case that did not decay has none)"
        return c
    iv = paired_interval(pair.iloc[:, 0].to_numpy(dtype=float), pair.iloc[:, 1].to_numpy(dtype=float))
    c.estimate, c.interval, c.p = iv.estimate, iv.format(3, "s"), p_value(iv)
    return c


def _comparisons(test: Test, g: pd.DataFrame, st: Study, col: str) -> list[Comparison]:
    if test.kind == "order":
        cases = [c for c in st.cases if c in set(g["case"])]
        paper = sorted(cases, key=lambda c: required(st.cases[c].paper_simulated, f"{st.name}/{c} paper.simulated"))
        return [compare(g, col, a, b) for a, b in itertools.pairwise(paper)]
    if test.kind == "faster":
        return [compare(g, col, *test.cases)]
    if test.kind == "any_faster":
        prefix, b = test.cases
        return [compare(g, col, c, b) for c in st.cases if c.startswith(prefix + "_")]
    return []


def _judge(test: Test, comps: list[Comparison]) -> tuple[str, str]:
    states = [c.state for c in comps]
    if test.kind == "order":
        verdict = (
            "refuted"
            if "refuted" in states
            else ("supported" if states and all(v == "supported" for v in states) else "not resolved")
        )
        return verdict, "; ".join(c.text() for c in comps)
    if test.kind == "faster":
        return states[0], comps[0].text()
    if not comps:
        return "not run", f"no {test.cases[0]}_* case"
    best = min(comps, key=lambda c: c.estimate if math.isfinite(c.estimate) else math.inf)
    if "supported" in states:
        return "supported", f"best {best.text()}"
    if all(v == "refuted" for v in states):
        return "refuted", f"all {len(comps)} slower; closest {best.text()}"
    return "not resolved", f"closest {best.text()}"


def calibration_ok(rec: dict | None) -> bool:
    """Whether a study's C reproduces its fit case: converged, or within 2 standard errors
    of its seed mean (no record: nothing was fitted, e.g. a set that takes another's C)."""
    return rec is None or bool(rec.get("converged") or rec.get("within_seed_noise"))


def _calibrated(rec: dict | None) -> tuple[str, str]:
    if rec is None:
        return "not run", "no calibration"
    text = f"C = {rec['value']:.4g} N s/m: {rec['achieved_decay_time']:.3f} s for {rec['target_decay_time']:g} s"
    if calibration_ok(rec):
        return "supported", text
    return ("refuted" if not rec.get("bracketed") else "not resolved"), text + " (" + rec.get("note", "") + ")"


def set_verdicts(s: HypothesisSet, g: pd.DataFrame, calibration: dict, measure: str) -> list[tuple[Test, str, str]]:
    """(test, verdict, evidence) of every test of a set on one engine's runs, read at
    `measure` (a test naming its own measure keeps it), Holm-corrected over the set's
    comparisons (see above)."""
    planned: list[tuple[Test, list[Comparison] | None]] = []
    for test in s.tests:
        if test.study not in s.studies or g[g["study"] == test.study].empty:
            planned.append((test, None))
            continue
        col = MEASURES[test.measure or measure]
        planned.append((test, _comparisons(test, g[g["study"] == test.study], s.studies[test.study], col)))
    family = [c for _, comps in planned if comps for c in comps]
    from damper_analysis.results.statistics import holm

    for c, adj in zip(family, holm([c.p for c in family]), strict=True):
        c.p_holm = float(adj)
    out = []
    for test, comps in planned:
        rec = calibration.get(test.study)
        if comps is None:
            out.append((test, "not run", f"{test.study} is not run by this set"))
        elif test.kind == "calibrated":
            out.append((test, *_calibrated(rec)))
        elif not calibration_ok(rec):
            assert rec is not None
            out.append(
                (
                    test,
                    "not scored",
                    f"the calibration did not converge (C = {rec['value']:.4g} N s/m gives "
                    f"{rec['achieved_decay_time']:.3f} s for {rec['target_decay_time']:g} s); read anyway: "
                    + _judge(test, comps)[1],
                )
            )
        else:
            out.append((test, *_judge(test, comps)))
    return out


def overall(states: list[str]) -> str:
    """A set's verdict: refuted if any test is, supported if all are, else not resolved."""
    if "refuted" in states:
        return "refuted"
    return "supported" if states and all(v == "supported" for v in states) else "not resolved"


def verdicts(hs: HypothesisStudy, runs: pd.DataFrame, calibrations: dict) -> pd.DataFrame:
    """One row per set x engine x measure x test, and one 'overall' row per set x engine x
    measure, on the set's own measure and on the headline measure (HEADLINE)."""
    rows = []
    for (name, engine), g in runs.groupby(["set", "engine"], sort=False):
        s = hs.set(cast(str, name))  # groupby keys are typed Hashable
        for measure in dict.fromkeys((s.measure, HEADLINE)):
            judged = set_verdicts(s, g, calibrations.get(s.calibration_owner(), {}), measure)
            base = {"set": name, "engine": engine, "measure": measure, "own_measure": measure == s.measure}
            for test, v, text in judged:
                rows.append({**base, "test": test.describe(), "verdict": v, "evidence": text})
            if judged:
                rows.append(
                    {**base, "test": "overall", "verdict": overall([v for _, v, _ in judged]), "evidence": s.hypothesis}
                )
    return pd.DataFrame(rows)


def headline_choice(cases: pd.DataFrame, baseline: str) -> dict:
    """Which measure is the headline, from the baseline set's seed spreads: the fit's time
    if its median relative spread over the cases of every study is at most half the
    crossing's, else the crossing. Returns the spreads per study and the choice."""
    g = cases[(cases["set"] == baseline)]
    per_study = {}
    ok = True
    for study, s in g.groupby("study", sort=False):
        cross = float(np.nanmedian(s["crossing_spread"]))
        fit = float(np.nanmedian(s["fit_spread"]))
        knee = float(np.nanmedian(s["knee_spread"]))
        per_study[study] = {"crossing": cross, "fit": fit, "knee": knee, "ratio_fit_to_crossing": fit / cross}
        ok = ok and fit <= 0.5 * cross
    return {"headline": "fit" if ok and per_study else "crossing", "spreads": per_study}


# -- tables for the report ---------------------------------------------------------------------------


def study_info(s: HypothesisSet) -> dict:
    """A set's studies as the crosscheck/threshold tables take them."""
    return {
        name: {
            "title": st.title,
            "fit": st.fit,
            "cases": {
                c.name: {"label": c.label, "paper_simulated": c.paper_simulated, "role": st.role(c.name)}
                for c in st.cases.values()
            },
        }
        for name, st in s.studies.items()
    }


def cpu_seconds(run_benchmarks: list[str], calibration_benchmarks: list[str]) -> dict:
    """CPU time of the study from the Snakemake benchmark files (the last attempt of each
    job): runs, calibrations and their sum, in s."""

    def total(files: list[str]) -> float:
        return float(sum(pd.read_csv(f, sep="\t").iloc[-1]["cpu_time"] for f in files))

    runs, cal = total(run_benchmarks), total(calibration_benchmarks)
    return {"runs": runs, "calibrations": cal, "total": runs + cal, "n_runs": len(run_benchmarks)}


def plain(x: Any) -> Any:
    """YAML-safe values (numpy scalars and tuples to Python)."""
    if isinstance(x, dict):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    if hasattr(x, "item"):
        return x.item()
    return x


def html_table(hs: HypothesisStudy, scores: pd.DataFrame, verdicts: pd.DataFrame, headline: dict) -> str:
    """Sets x studies: tau, p(order) and rms_log of each set's headline measure, on each
    engine; then every verdict with its evidence."""
    studies = list(dict.fromkeys(st for s in hs.sets.values() for st in s.studies))
    head = "".join(f"<th>{st}</th>" for st in studies)
    lines = [
        "<html><head><meta charset='utf-8'><style>td,th{padding:2px 8px;border-bottom:1px solid #ccc;"
        "vertical-align:top}table{border-collapse:collapse;font-family:sans-serif;font-size:13px}</style></head><body>",
        "<h3>What reproduces the paper</h3>",
        f"<p>Headline decay measure: <b>{headline.get('headline', '-')}</b>. Cell: Kendall tau of the order of the "
        "seed means against the paper's / probability of the paper's full order over bootstrap resamples of the "
        f"packing seeds / RMS of log(T/T_fit) - log(P/P_fit) over the predicted cases; {len(hs.seeds)} seeds.</p>",
        f"<table><tr><th>set</th><th>engine</th><th>measure</th>{head}<th>overall verdict</th></tr>",
    ]
    for name, s in hs.sets.items():
        for engine in hs.engines_of(name):
            sel = scores[(scores["set"] == name) & (scores["engine"] == engine) & (scores["measure"] == s.measure)]
            cells = []
            for st in studies:
                hit = sel[sel["study"] == st]
                if hit.empty:
                    cells.append("<td>-</td>")
                    continue
                r = hit.iloc[0]
                cells.append(
                    f"<td>{r['kendall_tau']:+.2f} / {r['p_order']:.2f} / {r['rms_log']:.3f}<br>"
                    f"<small>{r['order']}</small></td>"
                )
            v = verdicts[(verdicts["set"] == name) & (verdicts["engine"] == engine) & (verdicts["test"] == "overall")]
            verdict = v["verdict"].iloc[0] if len(v) else "-"
            lines.append(
                f"<tr><td><b>{name}</b><br><small>{s.title}</small></td><td>{engine}</td>"
                f"<td>{s.measure}</td>{''.join(cells)}<td>{verdict}</td></tr>"
            )
    lines.append(
        "</table><h4>Verdicts (criteria stated in the study file before the runs)</h4><table>"
        "<tr><th>set</th><th>engine</th><th>test</th><th>verdict</th><th>evidence</th></tr>"
    )
    for _, r in verdicts.iterrows():
        lines.append(
            f"<tr><td>{r['set']}</td><td>{r['engine']}</td><td>{r['test']}</td><td>{r['verdict']}</td>"
            f"<td><small>{r['evidence']}</small></td></tr>"
        )
    lines.append("</table>")
    refused = headline.get("refused") or {}
    if refused:
        lines.append("<h4>Cases a set cannot run</h4><ul>")
        for name, cases in refused.items():
            for key, msg in cases.items():
                lines.append(f"<li>{name}: {key}: <small>{msg}</small></li>")
        lines.append("</ul>")
    lines.append("</body></html>")
    return "\n".join(lines) + "\n"
