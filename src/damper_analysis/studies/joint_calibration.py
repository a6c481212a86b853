"""A calibration of several unknowns at once, as a study (studies/protocol.py): its file
(studies/calibration_spec.py, config/calibration/), its runs (studies/trials.py: ordinary
run folders), its tables (here) and its figures (studies/figures/calibration.py); the
statistics on numbers are results/inference.py's.

The rounds, each a set of ordinary run folders (restartable: `points.csv` keeps every
round's points once chosen, and a run folder that holds this scene's finished run is read,
not run):
  screen   Morris trajectories over every unknown (if `method.screening`); the unknowns no
           target feels beyond its seed spread are held at their nominal values;
  design   a Latin hypercube over the kept unknowns;
  refine1.. points drawn from the posterior where the emulators are least sure;
then per observed column (Table 2's simulated and measured decay times are two columns of
one set of runs) the posterior, every target's posterior predictive, and each target's
leave-one-out prediction. Outputs (in `workdir`): runs.csv, points.csv, screening.csv,
emulators.csv, and per column posterior_<column>.csv, summary_<column>.csv,
predictive_<column>.csv, loo_<column>.csv; calibration.yaml (the record: runs, CPU seconds,
the chains' diagnostics, the held unknowns).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np
import yaml

from damper_analysis.results import inference as inf
from damper_analysis.results.statistics import Interval, draws_interval
from damper_analysis.studies.calibration_spec import CalibrationSpec, SpecError, reading_sd_log
from damper_analysis.studies.protocol import Run, StudyProtocol
from damper_analysis.studies.trials import Applied, Case, DemSimulator, Simulator, cpu_seconds, untransformed


@dataclass
class Column:
    """One set of observations of the targets (NaN: not observed, predict only)."""

    name: str
    y: np.ndarray  # transformed scale
    obs_var: np.ndarray  # transformed scale
    fitted: np.ndarray  # bool: in the likelihood


@dataclass
class Problem:
    """What one calibration learns: the space of the unknowns, the simulator of the targets,
    the observed columns, and how (the spec's method)."""

    space: inf.Space
    simulator: Simulator
    columns: list[Column]
    seeds: list[int]
    screening: dict | None
    design_points: int
    design_seed: int
    rounds: int
    refine_points: int
    mcmc: dict
    level: float
    loo: bool = True
    labels: dict[str, str] = field(default_factory=dict)  # target -> what it is (for tables)


# --- from a spec ----------------------------------------------------------------------------


def table_cases(
    spec: CalibrationSpec, spec_path: Path, model_overrides: dict
) -> tuple[list[Case], dict[str, dict[str, float]]]:
    """The Table 2 cases of the spec as trial cases, and each case's paper values."""
    from damper_analysis.studies.tables import case_scene, compose, study_table

    table = spec.targets.table
    assert table is not None
    studies = study_table(spec_path.parent / table.file).studies
    wanted = table.cases
    cases, paper = [], {}
    for sname, study in studies.items():
        for cname, c in study.cases.items():
            key = f"{sname}/{cname}"
            if (wanted is not None and key not in wanted) or key in table.drop:
                continue
            values = {"simulated": c.paper_simulated, "measured": c.paper_measured}
            if all(values[col] is None for col in table.columns):
                continue
            longest = max(v for v in values.values() if v is not None)
            over = compose(
                spec.overrides, model_overrides, c.overrides, {"numerics.duration": table.duration_factor * longest}
            )
            material = case_scene(study.base, over).particles.groups[0].material.name
            cases.append(Case(key, study.base, over, sname, material, (f"{table.measure}@{table.threshold:g}",)))
            paper[key] = {k: float(v) for k, v in values.items() if v is not None}
    if wanted is not None:
        missing = sorted(set(wanted) - {c.name for c in cases})
        if missing:
            raise SpecError(f"targets.table.cases: {missing} are not cases with paper values in {table.file}")
    return cases, paper


def applied_unknowns(spec: CalibrationSpec, cases: list[Case]) -> tuple[list[inf.Unknown], list[Applied]]:
    """The spec's parameters expanded: one unknown each, or one per study or material of the
    cases (`name[group]`)."""
    unknowns, applied = [], []
    for p in spec.parameters:
        groups: list[str | None] = [None]
        if p.per is not None:
            found = {g for g in ((c.study if p.per == "study" else c.material) for c in cases) if g is not None}
            groups = [*sorted(found)]
        for g in groups:
            name = p.label if g is None else f"{p.label}[{g}]"
            unknowns.append(inf.Unknown(name, p.bounds[0], p.bounds[1], p.prior, p.mean, p.sd, p.nominal))
            applied.append(Applied(name, tuple(p.keys), p.per, g))
    return unknowns, applied


def observed_columns(spec: CalibrationSpec) -> list[str]:
    """The observed columns a spec calibrates, each on its own: the table's columns, or one
    `measured` column of the traces."""
    if spec.targets.table is not None:
        return list(spec.targets.table.columns)
    return ["measured"] if spec.targets.traces else []


def problem_from_spec(
    spec: CalibrationSpec, spec_path: str | Path, model: str, workdir: Path, log: Callable[[str], object] = print
) -> Problem:
    """The calibration problem of one model choice of a spec, its runs under `workdir`."""
    from damper_analysis.results.measured import read_measured
    from damper_analysis.studies.tables import compose
    from damper_analysis.studies.trials import trace_feature, transformed

    spec_path = Path(spec_path)
    model_over = spec.models[model]
    cases: list[Case] = []
    columns_y: dict[str, list[float]] = {}
    columns_var: dict[str, list[float]] = {}
    fitted: list[bool] = []
    labels: dict[str, str] = {}
    col_names = observed_columns(spec)
    for col in col_names:
        columns_y[col], columns_var[col] = [], []
    if spec.targets.table is not None:
        tcases, paper = table_cases(spec, spec_path, model_over)
        for c in tcases:
            cases.append(c)
            for f in c.features:
                labels[f"{c.name}:{f}"] = f"Table 2 {c.name} decay time ({f})"
                fitted.append(True)
                for col in col_names:
                    v = paper[c.name].get(col)
                    columns_y[col].append(math.log(v) if v else math.nan)
                    columns_var[col].append(reading_sd_log(spec.targets.table.reading_error, v) ** 2 if v else math.nan)
    for tr in spec.targets.traces:
        scene_path = (spec_path.parent / tr.scene).resolve()
        measured = read_measured(spec_path.parent / tr.measured)
        over = compose(spec.overrides, model_over, tr.overrides, {"numerics.duration": float(measured.t[-1])})
        from damper_analysis.studies.tables import case_scene

        scene = case_scene(scene_path, over)
        freq = scene.drive[1] if scene.drive else None
        case = Case(tr.name, scene_path, over, None, scene.particles.groups[0].material.name, tuple(tr.features))
        cases.append(case)
        for f in tr.features:
            value = transformed(f, trace_feature(measured.t, measured.x, f, freq))
            if not math.isfinite(value):
                raise SpecError(f"targets.traces[{tr.name}]: the measured trace {tr.measured} has no feature {f}")
            labels[f"{tr.name}:{f}"] = f"measured trace {tr.measured} ({f})"
            fitted.append(not tr.predict_only)
            for col in col_names:
                columns_y[col].append(value)
                columns_var[col].append(tr.reading_error**2)
    unknowns, applied = applied_unknowns(spec, cases)
    sim = DemSimulator(cases, applied, spec.method.engine, workdir, log=log)
    m = spec.method
    columns = [
        Column(c, np.array(columns_y[c]), np.array(columns_var[c]), np.array(fitted) & np.isfinite(columns_y[c]))
        for c in col_names
    ]
    problem = Problem(
        inf.Space(tuple(unknowns)),
        sim,
        columns,
        list(m.seeds),
        m.screening.model_dump() if m.screening else None,
        m.design.points,
        m.design.seed,
        m.refinement.rounds,
        m.refinement.points,
        m.mcmc.model_dump(),
        m.level,
        m.loo,
        labels,
    )
    runs = planned_runs(problem, len(cases))
    if runs > m.budget_runs:
        raise SpecError(
            f"method.budget_runs: the plan needs up to {runs} runs ({model}: {len(cases)} cases x "
            f"{len(m.seeds)} seeds x {planned_points(problem)} points), more than the budget {m.budget_runs}"
        )
    return problem


@dataclass(frozen=True)
class JointCalibrationStudy(StudyProtocol):
    """A calibration file as a study (studies/protocol.py): every model choice's runs under
    `<root>/<model>/` (trials.py's layout `runs/<case>/<point>/<engine>/seed<seed>`, the
    pipeline's: workflow/rules/joint_calibration.smk)."""

    path: Path
    spec: CalibrationSpec
    figures: ClassVar[str] = "damper_analysis.studies.figures.calibration"

    def problem(self, model: str, root: str | Path, log: Callable[[str], object] = print) -> Problem:
        return problem_from_spec(self.spec, self.path, model, Path(root) / model, log)

    @property
    def columns(self) -> list[str]:
        return observed_columns(self.spec)

    def planned_runs(self, engines: Iterable[str]) -> list[Run]:
        """The runs of every model's first round (`first_round`: known before any result),
        on the file's engine if it is among `engines`; the later rounds are run by the
        calibration itself (`calibrate_jointly`), into folders of the same layout."""
        engine = self.spec.method.engine
        if engine not in set(engines):
            return []
        runs = []
        for model in self.spec.models:
            problem = self.problem(model, Path("."), log=lambda m: None)
            sim = problem.simulator
            assert isinstance(sim, DemSimulator)
            _, points = first_round(problem)
            seen: set[tuple[str, str, int]] = set()
            for row in points:
                values = dict(zip(problem.space.names, map(float, row)))
                for case in sim.cases:
                    tag = sim.tag(case, values)
                    for seed in problem.seeds:
                        if (case.name, tag, seed) in seen:
                            continue  # a point that changes no unknown this case sees shares its run
                        seen.add((case.name, tag, seed))
                        keys = {"model": model, "case": case.name, "point": tag, "engine": engine, "seed": seed}
                        runs.append(Run(keys, case.base, sim.overrides(case, values, seed)))
        return runs


def load_study(path: str | Path) -> JointCalibrationStudy:
    """A calibration file as a study (validated: CalibrationSpec through the strict loader)."""
    from damper_analysis.studies.calibration_spec import load_calibration

    return JointCalibrationStudy(Path(path), load_calibration(path))


def planned_points(problem: Problem) -> int:
    k = problem.space.dim
    screen = problem.screening["trajectories"] * (k + 1) if problem.screening else 0
    return screen + problem.design_points + problem.rounds * problem.refine_points * len(problem.columns)


def planned_runs(problem: Problem, cases: int) -> int:
    """An upper bound of the runs (points x seeds x cases; points that leave a case's
    unknowns unchanged share its runs, so fewer are made)."""
    return planned_points(problem) * len(problem.seeds) * cases


# --- the rounds -----------------------------------------------------------------------------


@dataclass
class Rounds:
    """The design points so far (real units, every unknown) with the round each came from,
    and their values (points, seeds, targets)."""

    names: list[str]
    points: np.ndarray
    round: list[str]
    values: np.ndarray

    def add(self, name: str, pts: np.ndarray, vals: np.ndarray) -> None:
        self.points = np.vstack([self.points, pts]) if len(self.points) else pts
        self.values = np.concatenate([self.values, vals]) if len(self.values) else vals
        self.round += [name] * len(pts)


def _stored_points(path: Path, names: list[str]) -> dict[str, np.ndarray]:
    """The points of every round already chosen (points.csv), so a restart runs the same ones."""
    if not path.is_file():
        return {}
    out: dict[str, list[list[float]]] = {}
    with path.open() as fh:
        for row in csv.DictReader(fh):
            out.setdefault(row["round"], []).append([float(row[n]) for n in names])
    return {k: np.array(v) for k, v in out.items()}


def _write_points(path: Path, rounds: Rounds) -> None:
    tmp = path.with_suffix(".part")
    with tmp.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["round", *rounds.names])
        for r, p in zip(rounds.round, rounds.points):
            w.writerow([r, *(repr(float(v)) for v in p)])
    tmp.replace(path)


def fit_emulators(
    problem: Problem, kept: list[int], rounds: Rounds, cov: np.ndarray, targets: list[str]
) -> list[inf.Emulator]:
    """One emulator per target on the kept unknowns it depends on, trained on every point's
    seed mean with the seed mean's variance as its nugget."""
    dep = problem.simulator.depends()
    unit = problem.space.to_unit(rounds.points)[:, kept]
    emus = []
    for j, name in enumerate(targets):
        dims = [k for k, u in enumerate(kept) if dep[j, u]]
        v = rounds.values[:, :, j]
        n = np.sum(np.isfinite(v), axis=1)
        ok = n >= 1
        ybar = np.array([np.nanmean(r) if c else math.nan for r, c in zip(v, ok)])
        emus.append(inf.Emulator(name, dims, unit[ok], ybar[ok], cov[j, j] / n[ok], seed=j))
    return emus


@dataclass
class ColumnResult:
    column: str
    posterior: inf.Posterior
    predictive: list[dict]
    loo: list[dict]
    summary: list[dict]
    trends: list[dict] = field(default_factory=list)


@dataclass
class Result:
    problem: Problem
    rounds: Rounds
    targets: list[str]
    kept: list[str]
    held: dict[str, float]
    screening: inf.Screening | None
    emulators: list[inf.Emulator]
    seed_cov: np.ndarray
    columns: list[ColumnResult]
    sensitivity: list[dict] = field(default_factory=list)


def interval_columns(iv: Interval) -> dict:
    """A table's columns of a draws interval: median, ends, its label, kind and n."""
    return {
        "median": iv.estimate,
        "low": iv.low,
        "high": iv.high,
        "interval": iv.label() + " draws",
        "interval_kind": iv.kind,
        "n_draws": iv.n,
    }


def _observed(col: Column, cov: np.ndarray, targets: list[str]) -> inf.Observed:
    return inf.Observed(targets, col.y, cov, col.obs_var)


def trend_rows(
    problem: Problem, targets: list[str], col: Column, post: inf.Posterior, emus: list[inf.Emulator], cov: np.ndarray
) -> list[dict]:
    """Does the posterior reproduce each study's order of its observed values (Table 2's
    trends)? Per study of two or more observed cases (one target each; the first feature of
    a case), the share of posterior draws whose seed means (`inf.mean_draws`) follow the
    observed order, and whose one run per case (the seed covariance added: what one packing
    per case, as the paper ran, gives) does; then every study at once."""
    study_of = {c.name: c.study for c in getattr(problem.simulator, "cases", [])}
    groups: dict[str, list[int]] = {}
    seen: set[str] = set()
    for j, t in enumerate(targets):
        case = t.split(":")[0]
        st = study_of.get(case)
        if st is not None and case not in seen and math.isfinite(col.y[j]):
            seen.add(case)
            groups.setdefault(st, []).append(j)
    groups = {k: v for k, v in groups.items() if len(v) >= 2}
    if not groups:
        return []
    rng = np.random.default_rng(problem.mcmc["seed"] + 7)
    means = inf.mean_draws(post, emus, rng)
    one_run = means + rng.multivariate_normal(np.zeros(len(targets)), np.nan_to_num(cov), size=len(means))
    rows, all_mean, all_run = [], np.ones(len(means), bool), np.ones(len(means), bool)
    for st, idx in groups.items():
        order = [idx[i] for i in np.argsort(col.y[idx])]  # fastest first
        ok_mean = np.all(np.diff(means[:, order], axis=1) > 0, axis=1)
        ok_run = np.all(np.diff(one_run[:, order], axis=1) > 0, axis=1)
        all_mean &= ok_mean
        all_run &= ok_run
        rows.append(
            {
                "study": st,
                "observed_order": " < ".join(targets[j].split(":")[0].split("/")[-1] for j in order),
                "share_seed_mean": float(np.mean(ok_mean)),
                "share_one_run": float(np.mean(ok_run)),
                "n_draws": len(means),
            }
        )
    rows.append(
        {
            "study": "all",
            "observed_order": "every study's at once",
            "share_seed_mean": float(np.mean(all_mean)),
            "share_one_run": float(np.mean(all_run)),
            "n_draws": len(means),
        }
    )
    return rows


def first_round(problem: Problem) -> tuple[str, np.ndarray]:
    """The round whose points are known before any run (real units, every unknown): the
    screening's Morris trajectories, or without screening the Latin-hypercube design over
    every unknown. (The design after a screening spans the kept unknowns only, and the
    refinement points follow the posterior: both are chosen from runs.)"""
    space = problem.space
    if problem.screening:
        s = problem.screening
        return "screen", space.from_unit(inf.morris_design(space, s["trajectories"], s["levels"], s["seed"]))
    return "design", space.from_unit(inf.latin_design(space.dim, problem.design_points, problem.design_seed))


def calibrate_jointly(problem: Problem, workdir: str | Path, log: Callable[[str], object] = print) -> Result:
    """The rounds (module docstring) and the per-column inference; writes the tables."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    space, sim = problem.space, problem.simulator
    targets = list(sim.targets)
    case_of = [t.split(":")[0] for t in targets]
    stored = _stored_points(workdir / "points.csv", space.names)
    rounds = Rounds(space.names, np.zeros((0, space.dim)), [], np.zeros((0, len(problem.seeds), len(targets))))

    def run_round(name: str, choose: Callable[[], np.ndarray]) -> None:
        pts = stored[name] if name in stored else choose()
        log(f"round {name}: {len(pts)} points x {len(problem.seeds)} seeds")
        rounds.add(name, pts, sim.evaluate(pts, problem.seeds))
        _write_points(workdir / "points.csv", rounds)

    kept = list(range(space.dim))
    screening = None
    first, first_points = first_round(problem)
    if problem.screening:
        s = problem.screening
        run_round(first, lambda: first_points)
        cov = inf.seed_covariance(rounds.values, case_of)
        ybar = np.nanmean(rounds.values, axis=1)
        screening = inf.morris_screening(
            space,
            space.to_unit(rounds.points),
            ybar,
            targets,
            np.sqrt(np.diag(cov)),
            len(problem.seeds),
            s["threshold"],
        )
        kept = [i for i, n in enumerate(space.names) if n in screening.kept]
        log(f"screening keeps {screening.kept}; holds {screening.dropped}")
    held = {space.names[i]: space.unknowns[i].held for i in range(space.dim) if i not in kept}
    sub = inf.Space(tuple(space.unknowns[i] for i in kept))

    def full(unit_sub: np.ndarray) -> np.ndarray:
        pts = np.tile([u.held for u in space.unknowns], (len(unit_sub), 1)).astype(float)
        pts[:, kept] = sub.from_unit(unit_sub)
        return pts

    if problem.screening:
        run_round("design", lambda: full(inf.latin_design(sub.dim, problem.design_points, problem.design_seed)))
    else:
        run_round(first, lambda: first_points)
    mc = problem.mcmc
    mc_args = {k: mc[k] for k in ("walkers", "steps", "burn", "thin")}

    def infer() -> tuple[list[inf.Emulator], np.ndarray, list[inf.Posterior]]:
        cov = inf.seed_covariance(rounds.values, case_of)
        emus = fit_emulators(problem, kept, rounds, cov, targets)
        posts = []
        for c, col in enumerate(problem.columns):
            idx = [int(i) for i in np.flatnonzero(col.fitted)]
            obs = _observed(col, cov, targets).subset(idx)
            posts.append(inf.sample_posterior(sub, [emus[i] for i in idx], obs, seed=mc["seed"] + 100 * c, **mc_args))
        return emus, cov, posts

    for r in range(problem.rounds):
        emus, cov, posts = infer()

        def choose(emus: list[inf.Emulator] = emus, cov: np.ndarray = cov, posts: list = posts) -> np.ndarray:
            new: list[np.ndarray] = []
            for c, col in enumerate(problem.columns):
                idx = [int(i) for i in np.flatnonzero(col.fitted)]
                existing = (
                    np.vstack([sub.to_unit(rounds.points[:, kept]), *new])
                    if new
                    else sub.to_unit(rounds.points[:, kept])
                )
                pts = inf.refinement_points(
                    posts[c],
                    [emus[i] for i in idx],
                    _observed(col, cov, targets).subset(idx),
                    problem.refine_points,
                    existing,
                )
                new.append(pts)
            return full(np.vstack(new))

        run_round(f"refine{r + 1}", choose)
    emus, cov, posts = infer()
    rng = np.random.default_rng(mc["seed"])
    results = []
    for c, col in enumerate(problem.columns):
        post = posts[c]
        log(
            f"{col.name}: posterior of {post.draws.shape[0]} draws, acceptance {post.acceptance:.2f}, "
            f"tau {max(post.autocorr):.0f} steps of {post.steps}{'' if post.converged else ' (NOT converged)'}"
        )
        preds = []
        for j, name in enumerate(targets):
            obs = float(col.y[j]) if math.isfinite(col.y[j]) else None
            p = inf.predictive(post, emus[j], cov[j, j], float(col.obs_var[j]) if obs is not None else 0.0, obs, rng)
            iv = draws_interval(
                np.asarray(untransformed(name.split(":")[1], p.draws)), problem.level, "predictive interval"
            )
            value = float(untransformed(name.split(":")[1], col.y[j])) if obs is not None else math.nan
            preds.append(
                {
                    "target": name,
                    "what": problem.labels.get(name, name),
                    "role": "fitted" if col.fitted[j] else "predicted",
                    "observed": value,
                    **interval_columns(iv),
                    "inside": bool(iv.low <= value <= iv.high) if obs is not None else None,
                    "log_predictive_density": p.log_density,
                    "seed_sd_log": math.sqrt(cov[j, j]),
                    # the emulator's own sd at the posterior: what a larger design would remove
                    "emulator_sd_log": math.sqrt(float(np.mean(emus[j].predict(post.unit)[1]))),
                }
            )
        loo = []
        if problem.loo:
            fitted_idx = [int(i) for i in np.flatnonzero(col.fitted)]
            if len(fitted_idx) >= 2:
                fit = inf.Fit(sub, [emus[i] for i in fitted_idx], _observed(col, cov, targets).subset(fitted_idx), post)
                for row in inf.loo_scores(fit, seed=mc["seed"] + 1000 * (c + 1), level=problem.level, **mc_args):
                    f = row["target"].split(":")[1]
                    for k in ("observed", "predicted_median", "low", "high"):
                        row[k] = float(untransformed(f, row[k]))
                    row["interval"] = (
                        f"{100 * problem.level:g} % predictive interval, n = {row['n_draws']} draws, leave-one-out"
                    )
                    row["interval_kind"] = "predictive interval"
                    loo.append(row)
        summary = []
        for i, name in enumerate(sub.names):
            iv = draws_interval(post.draws[:, i], problem.level, "credible interval")
            u = sub.unknowns[i]
            summary.append(
                {
                    "unknown": name,
                    "low_bound": u.low,
                    "high_bound": u.high,
                    "mean": float(np.mean(post.draws[:, i])),
                    **interval_columns(iv),
                    # the interval's share of the bounds: ~0.9 = the targets say nothing of it
                    "width_share": (iv.high - iv.low) / (u.high - u.low),
                    "autocorr_steps": post.autocorr[i],
                }
            )
        for name, v in held.items():
            summary.append({"unknown": name, "median": v, "interval": "held (screened out)"})
        trends = trend_rows(problem, targets, col, post, emus, cov)
        results.append(ColumnResult(col.name, post, preds, loo, summary, trends))
    sensitivity = inf.main_effects(sub, emus, np.random.default_rng(mc["seed"] + 3))
    for row in sensitivity:
        j = targets.index(row["target"])
        row["seed_sd_log"] = math.sqrt(cov[j, j])
        row["ratio_to_seed_sd"] = row["main_effect"] / row["seed_sd_log"]
    result = Result(problem, rounds, targets, sub.names, held, screening, emus, cov, results, sensitivity)
    write_result(result, workdir)
    return result


# --- outputs --------------------------------------------------------------------------------


def _write_csv(path: Path, rows: list[dict]) -> None:
    if not rows:
        path.write_text("")
        return
    keys: list[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    tmp = path.with_suffix(".part")
    with tmp.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    tmp.replace(path)


def write_result(result: Result, workdir: Path) -> None:
    """The calibration's tables and record (module docstring)."""
    sim = result.problem.simulator
    records = getattr(sim, "records", [])
    runs = [
        {**{k: v for k, v in asdict(r).items() if k not in ("values", "point")}, **r.values, **r.point} for r in records
    ]
    _write_csv(workdir / "runs.csv", runs)
    if result.screening is not None:
        _write_csv(workdir / "screening.csv", result.screening.rows())
    _write_csv(
        workdir / "emulators.csv",
        [
            {
                "target": e.name,
                "unknowns": " ".join(result.kept[d] for d in e.dims),
                "length_scales": " ".join(f"{v:.3g}" for v in e.length_scales),
                "seed_sd_log": math.sqrt(result.seed_cov[j, j]),
            }
            for j, e in enumerate(result.emulators)
        ],
    )
    _write_csv(workdir / "sensitivity.csv", result.sensitivity)
    for c in result.columns:
        _write_csv(workdir / f"trends_{c.column}.csv", c.trends)
        _write_csv(
            workdir / f"posterior_{c.column}.csv",
            [dict(zip(c.posterior.names, map(float, row))) for row in c.posterior.draws],
        )
        _write_csv(workdir / f"summary_{c.column}.csv", c.summary)
        _write_csv(workdir / f"predictive_{c.column}.csv", c.predictive)
        _write_csv(workdir / f"loo_{c.column}.csv", c.loo)
    unique = {r.folder: r for r in records}
    record = {
        "targets": result.targets,
        "unknowns": result.problem.space.names,
        "kept": result.kept,
        "held": result.held,
        "seeds": result.problem.seeds,
        "points": {name: result.rounds.round.count(name) for name in dict.fromkeys(result.rounds.round)},
        "runs": len(unique),
        "runs_made_now": sum(1 for r in unique.values() if not r.reused),
        "runs_failed": sum(1 for r in unique.values() if r.error),
        "cpu_seconds_now": float(sum(r.cpu_seconds for r in unique.values())),
        "runs_made_total": cpu_seconds(workdir)[0],
        "cpu_seconds_total": cpu_seconds(workdir)[1],
        "level": result.problem.level,
        "columns": {
            c.column: {
                "draws": int(c.posterior.draws.shape[0]),
                "acceptance": c.posterior.acceptance,
                "autocorr_steps": c.posterior.autocorr,
                "steps": c.posterior.steps,
                "walkers": c.posterior.walkers,
                "converged": c.posterior.converged,
                "loo_inside": sum(1 for r in c.loo if r["inside"]),
                "loo_targets": len(c.loo),
                "loo_log_predictive_density": float(sum(r["log_predictive_density"] for r in c.loo)) if c.loo else None,
            }
            for c in result.columns
        },
    }
    (workdir / "calibration.yaml").write_text(yaml.safe_dump(_plain(record), sort_keys=False))
    (workdir / "calibration.html").write_text(result_html(result, record, f"Joint calibration, model {workdir.name}"))


def result_html(result: Result, record: dict, title: str) -> str:
    """The calibration as one small HTML page (the report's section): per observed column
    the posterior (credible intervals, their share of the bounds), each target's posterior
    predictive and leave-one-out intervals against its observed value, the trends; then what
    the targets feel of each unknown (the emulators' main effects against one run's seed
    spread), the runs and CPU time. Every name from the file is escaped."""
    import html

    esc = html.escape
    pct = f"{100 * result.problem.level:g} %"

    def num(v: object, fmt: str = ".3g") -> str:
        return format(v, fmt) if isinstance(v, (int, float)) and math.isfinite(v) else "-"

    def table(head: list[str], rows: list[list[str]]) -> str:
        out = "<table><tr>" + "".join(f"<th>{esc(h)}</th>" for h in head) + "</tr>"
        return out + "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in rows) + "</table>"

    cpu_h = record["cpu_seconds_total"] / 3600
    lines = [
        "<html><head><meta charset='utf-8'><style>body{font-family:sans-serif;font-size:13px;max-width:1100px}"
        "td,th{padding:2px 8px;border-bottom:1px solid #ccc;text-align:left}table{border-collapse:collapse;margin-bottom:12px}h4{margin:10px 0 4px}"
        ".no{color:#b00;font-weight:bold}</style></head><body>",
        f"<h2>{esc(title)}</h2>",
        f"<p>Unknowns: {esc(', '.join(result.problem.space.names))}; held (screened out): "
        f"{esc(', '.join(f'{k} = {v:g}' for k, v in result.held.items()) or 'none')}. Design: "
        f"{esc(', '.join(f'{k} {v}' for k, v in record['points'].items()))} points x {len(result.problem.seeds)} "
        f"packing seeds; {record['runs']} runs, {record['cpu_seconds_total']:.0f} CPU-s of runs ({cpu_h:.2f} CPU-h) "
        "over every restart. Intervals: central "
        f"{pct} of the posterior (credible) or posterior predictive draws; n = draws.</p>",
    ]
    loo_of = {c.column: {r["target"]: r for r in c.loo} for c in result.columns}
    for c in result.columns:
        info = record["columns"][c.column]
        conv = "converged" if info["converged"] else "NOT converged"
        lines.append(f"<h3>Column {esc(c.column)}</h3>")
        lines.append(
            f"<p>Posterior: {info['draws']} draws, {info['walkers']} walkers x {info['steps']} steps, acceptance "
            f"{info['acceptance']:.2f}, {conv} (emcee: steps &gt;= 50 x the autocorrelation time). Leave-one-out: "
            f"{info['loo_inside']} of {info['loo_targets']} targets inside their {pct} predictive interval.</p>"
        )
        lines.append("<h4>Posterior</h4>")
        rows = []
        for r in c.summary:
            if "low" not in r:
                rows.append([esc(str(r["unknown"])), "-", num(r["median"]), esc(str(r["interval"])), "-"])
                continue
            rows.append(
                [
                    esc(str(r["unknown"])),
                    f"[{num(r['low_bound'])}, {num(r['high_bound'])}]",
                    num(r["median"]),
                    f"[{num(r['low'])}, {num(r['high'])}]",
                    num(r["width_share"], ".2f"),
                ]
            )
        lines.append(
            table(
                ["unknown", "bounds", "median", f"{pct} credible interval", "width / bounds (~0.9: not learned)"], rows
            )
        )
        lines.append(
            f"<h4>Predictions</h4><p>Each target's {pct} posterior predictive interval (what one more run, or one "
            "more reading, would give: the posterior, the emulator's own variance, one run's seed spread, the "
            "reading error) with every target fitted, and with the target left out (leave-one-out); the "
            "emulator's own sd at the posterior (what more design points would remove) beside one run's seed sd.</p>"
        )
        rows = []
        for r in c.predictive:
            loo = loo_of[c.column].get(r["target"], {})
            inside = {True: "yes", False: "<span class='no'>no</span>", None: "-"}
            rows.append(
                [
                    esc(r["target"]),
                    esc(r["role"]),
                    num(r["observed"]),
                    num(r["median"]),
                    f"[{num(r['low'])}, {num(r['high'])}]",
                    inside[r["inside"]],
                    f"[{num(loo['low'])}, {num(loo['high'])}]" if loo else "-",
                    inside[loo.get("inside")] if loo else "-",
                    num(r.get("emulator_sd_log")),
                    num(r.get("seed_sd_log")),
                ]
            )
        lines.append(
            table(
                [
                    "target",
                    "role",
                    "observed",
                    "predictive median",
                    f"{pct} predictive interval",
                    "inside",
                    f"leave-one-out {pct} interval",
                    "inside",
                    "emulator sd (log)",
                    "seed sd (log)",
                ],
                rows,
            )
        )
        if c.trends:
            rows = [
                [
                    esc(r["study"]),
                    esc(r["observed_order"]),
                    num(r["share_seed_mean"], ".2f"),
                    num(r["share_one_run"], ".2f"),
                ]
                for r in c.trends
            ]
            lines.append(
                "<h4>Trends</h4><p>The share of posterior draws (n = "
                f"{c.trends[0]['n_draws']}) whose seed means, and whose one run per case, follow the observed order.</p>"
            )
            lines.append(table(["study", "observed order", "share (seed means)", "share (one run per case)"], rows))
    if result.sensitivity:
        lines.append(
            "<h3>What the targets feel</h3><p>Main effect of each unknown on each target (the range of the "
            "emulator's mean over the unknown's bounds, the others averaged over the prior; log scale) over one "
            "run's seed spread (sd of the log): below ~1 a target cannot tell the unknown from packing noise; - where a target does not depend on it.</p>"
        )
        unknowns = list(dict.fromkeys(r["unknown"] for r in result.sensitivity))
        ratio = {(r["target"], r["unknown"]): r["ratio_to_seed_sd"] for r in result.sensitivity}
        rows = [
            [esc(t)] + [num(ratio.get((t, u)), ".2f") for u in unknowns]
            for t in dict.fromkeys(r["target"] for r in result.sensitivity)
        ]
        lines.append(table(["target (main effect / seed sd)", *unknowns], rows))
    lines.append("</body></html>")
    return "\n".join(lines) + "\n"


def _plain(x: object) -> object:
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return x.item()
    return x


def run_spec(
    spec_path: str | Path, outdir: str | Path, models: list[str] | None = None, log: Callable[[str], object] = print
) -> dict[str, Result]:
    """Every model choice of a calibration file (or those named), each in `outdir/<model>/`."""
    from damper_analysis.studies.calibration_spec import load_calibration

    spec = load_calibration(spec_path)
    chosen = models or list(spec.models)
    unknown = [m for m in chosen if m not in spec.models]
    if unknown:
        raise SpecError(f"models {unknown}: not in {spec_path} (it has {', '.join(spec.models)})")
    problems = {m: problem_from_spec(spec, spec_path, m, Path(outdir) / m, log) for m in chosen}  # all checked first
    return {m: calibrate_jointly(p, Path(outdir) / m, log) for m, p in problems.items()}


def write_figures(result: Result, workdir: str | Path, truths: dict[str, float] | None = None) -> list[Path]:
    """corner_<column>.png (the posterior, on the prior bounds) and predictive.png (every
    target's posterior predictive interval, its leave-one-out one, the observed value)."""
    from damper_analysis.studies.figures.calibration import corner_figure, predictive_figure

    workdir = Path(workdir)
    space = result.problem.space.subspace(result.kept)
    out = []
    for c in result.columns:
        out.append(
            corner_figure(
                c.posterior.draws,
                space.names,
                workdir / f"corner_{c.column}.png",
                bounds=[(u.low, u.high) for u in space.unknowns],
                truths=[truths[n] for n in space.names] if truths else None,
                title=f"posterior, {c.column} ({c.posterior.draws.shape[0]} draws)",
                level=result.problem.level,
            )
        )
    panels = {}
    for c in result.columns:
        loo = {r["target"]: r for r in c.loo}
        panels[c.column] = [
            {**r, "loo_low": loo.get(r["target"], {}).get("low"), "loo_high": loo.get(r["target"], {}).get("high")}
            for r in c.predictive
        ]
    level = f"{100 * result.problem.level:g} %"
    out.append(predictive_figure(panels, workdir / "predictive.png", title=f"{level} posterior predictive intervals"))
    return out
