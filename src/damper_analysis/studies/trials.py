"""The trial runs of a calibration: what the model gives at a point of the unknowns.

A `Simulator` maps design points (the unknowns' values) and packing seeds to target values
(each in its transformed scale). `DemSimulator` runs each target's case as an ordinary run
folder through the batch API (`runner.run_batch`), under
`<workdir>/runs/<case>/<point tag>/<engine>/seed<seed>` (the pipeline's layout, run.smk), the point tag a hash of the values of the
unknowns that case depends on; a folder whose finished run recorded the same scene is read,
not run again, so an interrupted calibration resumes where it stopped and two points that
differ only in unknowns a case does not see share its runs. `ClosedFormSimulator` is the
two-regime envelope of a free decay in closed form with a seeded packing noise, for a
recovery test that runs in seconds through the same inference.

Target features are read from a trace's (t, box_x) by the same code for a run and for a
measured rig trace (`trace_feature`): `crossing@Q`, the envelope's threshold crossing at Q
x the release (results/envelope.py crossing_time), `fit@Q`, the two-regime fit's time to it
(fit_envelope, as metrics.json's fit_decay_time), `amplitude` and `phase` of a
force-driven box's steady response (results/forced.py steady_response). Times and
amplitudes are fitted as their log (a seed spread that is relative; a positive value).
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import numpy as np

from damper_analysis.model.scene import Scene

if TYPE_CHECKING:
    import pandas as pd


def feature_transform(feature: str) -> str:
    """'log' for a time or an amplitude, 'none' for a phase."""
    return "none" if feature == "phase" else "log"


def transformed(feature: str, value: float) -> float:
    if not math.isfinite(value):
        return math.nan
    if feature_transform(feature) == "log":
        return math.log(value) if value > 0 else math.nan
    return value


def untransformed(feature: str, value: np.ndarray | float) -> np.ndarray | float:
    return np.exp(value) if feature_transform(feature) == "log" else value


def trace_feature(t: np.ndarray, x: np.ndarray, feature: str, drive_frequency: float | None = None) -> float:
    """One feature of a displacement trace (module docstring), NaN where the trace has none
    (a decay that never reaches Q, a fit that did not converge, no whole steady cycle)."""
    from damper_analysis.results.envelope import EXTRA_PEAKS, crossing_time, fit_envelope
    from damper_analysis.results.forced import steady_response, steady_skip

    if feature in ("amplitude", "phase"):
        if drive_frequency is None:
            raise ValueError(f"feature {feature!r} needs a force-driven scene (its drive frequency)")
        steady = steady_response(t, x, drive_frequency, steady_skip(float(t[-1]), drive_frequency))
        if steady is None:
            return math.nan
        return float(steady.amplitude if feature == "amplitude" else steady.phase)
    kind, q_text = feature.split("@")
    q = float(q_text)
    if kind == "crossing":
        return float(crossing_time(t, x, q))
    fit = fit_envelope(t, x, floor=q, extra=EXTRA_PEAKS)
    return float(fit.time_to(q * abs(float(x[0])))) if fit.converged else math.nan


@dataclass(frozen=True)
class Case:
    """What one target is read from: a scene (base + overrides), the groups its per-study or
    per-material unknowns are matched on, and the features read from its trace."""

    name: str  # e.g. number/n30 or a trace's name
    base: Path
    overrides: dict
    study: str | None
    material: str | None
    features: tuple[str, ...]


@dataclass(frozen=True)
class Applied:
    """How an unknown reaches a case: the scene keys its one value sets, and the group (study
    or material) a per-group unknown belongs to (None: every case)."""

    name: str
    keys: tuple[str, ...]
    per: str | None = None
    group: str | None = None

    def applies(self, case: Case) -> bool:
        if self.per is None:
            return True
        return (case.study if self.per == "study" else case.material) == self.group


class Simulator(Protocol):
    """Design points (n, unknowns; real units) and seeds -> target values (n, seeds, targets),
    NaN for a run that failed or a feature it does not have."""

    @property
    def targets(self) -> list[str]: ...

    def depends(self) -> np.ndarray:
        """(targets, unknowns) booleans: which unknowns each target's model sees."""
        ...

    def evaluate(self, points: np.ndarray, seeds: Sequence[int]) -> np.ndarray: ...


@dataclass
class RunRecord:
    """One trial run, for runs.csv: where it ran, what it read, its CPU seconds."""

    case: str
    tag: str
    seed: int
    folder: str  # relative to the calibration's folder
    reused: bool
    cpu_seconds: float
    error: str
    values: dict[str, float]
    point: dict[str, float]


@dataclass
class DemSimulator:
    """Targets read from DEM runs (module docstring); `engine` the run's engine."""

    cases: list[Case]
    applied: list[Applied]
    engine: str
    workdir: Path
    options: dict = field(default_factory=dict)
    log: Callable[[str], object] = print
    records: list[RunRecord] = field(default_factory=list)

    @property
    def targets(self) -> list[str]:
        return [f"{c.name}:{f}" for c in self.cases for f in c.features]

    def _target_cases(self) -> list[tuple[int, str]]:
        return [(i, f) for i, c in enumerate(self.cases) for f in c.features]

    def depends(self) -> np.ndarray:
        return np.array([[a.applies(self.cases[i]) for a in self.applied] for i, _ in self._target_cases()])

    def overrides(self, case: Case, values: dict[str, float], seed: int) -> dict:
        """The case's overrides of its base scene at a point and a packing seed."""
        from damper_analysis.studies.tables import compose

        point = {key: values[a.name] for a in self.applied if a.applies(case) for key in a.keys}
        return compose(case.overrides, point, {"particles.seed": int(seed)})

    def scene(self, case: Case, values: dict[str, float], seed: int) -> Scene:
        from damper_analysis.studies.tables import case_scene

        return case_scene(case.base, self.overrides(case, values, seed))

    def tag(self, case: Case, values: dict[str, float]) -> str:
        seen = {a.name: round(float(values[a.name]), 12) for a in self.applied if a.applies(case)}
        return "p" + hashlib.sha256(json.dumps(seen, sort_keys=True).encode()).hexdigest()[:10]

    def folder(self, case: Case, tag: str, seed: int) -> Path:
        return self.workdir / "runs" / case.name / tag / self.engine / f"seed{seed}"

    def evaluate(self, points: np.ndarray, seeds: Sequence[int]) -> np.ndarray:
        from damper_analysis.runner import BatchRun, run_batch

        names = [a.name for a in self.applied]
        out = np.full((len(points), len(seeds), len(self.targets)), np.nan)
        col = {t: j for j, t in enumerate(self.targets)}
        todo: list[tuple[int, int, Case, BatchRun, dict]] = []
        for p, row in enumerate(np.atleast_2d(points)):
            values = dict(zip(names, map(float, row)))
            for case in self.cases:
                tag = self.tag(case, values)
                for s, seed in enumerate(seeds):
                    scene = self.scene(case, values, seed)
                    outdir = self.folder(case, tag, seed)
                    done = finished(outdir, scene)
                    if done is not None:
                        self._store(out, col, p, s, case, done, scene)
                        self._record(case, tag, seed, outdir, True, 0.0, "", out[p, s], col, values)
                    else:
                        todo.append((p, s, case, BatchRun(scene, outdir), values))
        unique: dict[Path, BatchRun] = {}
        for _, _, _, run, _ in todo:
            unique.setdefault(run.outdir, run)
        if unique:
            self.log(
                f"{len(unique)} runs to do ({len(todo) - len(unique)} shared), {sum(1 for r in self.records if r.reused)} reused"
            )
        cpu: dict[Path, float] = {}
        for k, run in enumerate(unique.values()):
            c0 = cpu_time()
            run_batch([run], self.engine, **self.options)
            cpu[run.outdir] = cpu_time() - c0
            with (self.workdir / CPU_LOG).open("a") as fh:  # every run's CPU, across restarts
                fh.write(f"{run.outdir.relative_to(self.workdir)},{cpu[run.outdir]:.3f},{int(run.error is None)}\n")
            failed = f" FAILED: {run.error}" if run.error else ""
            self.log(f"  run {k + 1}/{len(unique)} {run.outdir}: {cpu[run.outdir]:.1f} CPU-s{failed}")
        for p, s, case, run, values in todo:
            done_run = unique[run.outdir]
            if done_run.trace is not None:
                self._store(out, col, p, s, case, done_run.trace.table, done_run.scene)
            self._record(
                case,
                run.outdir.parent.parent.name,
                int(run.outdir.name.removeprefix("seed")),
                run.outdir,
                run is not done_run,
                cpu[run.outdir] if run is done_run else 0.0,
                str(done_run.error or ""),
                out[p, s],
                col,
                values,
            )
        return out

    def _store(self, out: np.ndarray, col: dict, p: int, s: int, case: Case, table: pd.DataFrame, scene: Scene) -> None:
        t, x = table["t"].to_numpy(), table["box_x"].to_numpy()
        freq = scene.drive[1] if scene.drive else None
        for f in case.features:
            out[p, s, col[f"{case.name}:{f}"]] = transformed(f, trace_feature(t, x, f, freq))

    def _record(
        self,
        case: Case,
        tag: str,
        seed: int,
        outdir: Path,
        reused: bool,
        cpu: float,
        error: str,
        row: np.ndarray,
        col: dict[str, int],
        values: dict[str, float],
    ) -> None:
        self.records.append(
            RunRecord(
                case.name,
                tag,
                int(seed),
                outdir.relative_to(self.workdir).as_posix(),
                bool(reused),
                float(cpu),
                error,
                {f: float(row[col[f"{case.name}:{f}"]]) for f in case.features},
                dict(values),
            )
        )


CPU_LOG = "cpu_seconds.csv"  # folder,cpu_seconds,ok: one line per run made, appended (no header)


def cpu_time() -> float:
    """CPU seconds of this process and of its finished children (LIGGGHTS and YADE run as
    child processes, which `time.process_time` does not count)."""
    import resource

    own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def cpu_seconds(workdir: Path) -> tuple[int, float]:
    """The runs made under `workdir` so far (over every restart) and their CPU seconds."""
    path = Path(workdir) / CPU_LOG
    if not path.is_file():
        return 0, 0.0
    rows = [line.split(",") for line in path.read_text().splitlines() if line.count(",") == 2]
    return len(rows), float(sum(float(r[1]) for r in rows))


def finished(outdir: Path, scene: Scene) -> pd.DataFrame | None:
    """The trace table of a finished run in `outdir` of exactly this scene, else None (no
    run, an unfinished or failed one, or another scene's: then it is run again)."""
    from damper_analysis.results.trace import TraceError, read_trace

    if not (outdir / "trace.json").is_file():
        return None
    try:
        trace = read_trace(outdir)
    except (TraceError, OSError, ValueError):
        return None
    if trace.meta.get("scene_hash") != scene.digest():
        return None
    return trace.table


@dataclass
class ClosedFormSimulator:
    """The two-regime envelope of a free decay in closed form (results/envelope.py's model):
    dA/dt = -(r + lambda A), so A(t) = (A0 + r/lambda) exp(-lambda t) - r/lambda and the time
    to q A0 is ln((A0 + r/lambda) / (q A0 + r/lambda)) / lambda, with lambda = C / (2 M) the
    damper's rate (1/s) and r the fill's friction-like rate (m/s). One run (one packing)
    multiplies its times each by exp(sd_log (0.8 z0 + 0.6 z_q)), z ~ N(0, 1) seeded by
    (seed, point): a spread the run's times share (correlation 0.64) and one of each; any
    change of the point, a nuisance unknown's too, is another packing, as in a DEM run.
    Unknowns by name: `lambda` and `r`; any other changes no time (what a screening must
    drop). The targets (log times) of `crossing@Q` for the Q given. A model whose truth is
    known, for recovery tests and studies through the same inference as a DEM calibration."""

    thresholds: Sequence[float]
    names: Sequence[str]
    amplitude: float = 0.005
    sd_log: float = 0.05
    base_seed: int = 0

    @property
    def targets(self) -> list[str]:
        return [f"decay:crossing@{q:g}" for q in self.thresholds]

    def depends(self) -> np.ndarray:
        return np.array([[n in ("lambda", "r") for n in self.names] for _ in self.thresholds])

    def times(self, lam: float, r: float) -> np.ndarray:
        a0, c = self.amplitude, r / lam
        return np.array([math.log((a0 + c) / (q * a0 + c)) / lam for q in self.thresholds])

    def evaluate(self, points: np.ndarray, seeds: Sequence[int]) -> np.ndarray:
        out = np.zeros((len(points), len(seeds), len(self.thresholds)))
        for p, row in enumerate(np.atleast_2d(points)):
            v = dict(zip(self.names, map(float, row)))
            base = np.log(self.times(v["lambda"], v["r"]))
            for s, seed in enumerate(seeds):
                key = json.dumps([int(seed) + 1_000_000 * self.base_seed, [round(float(x), 12) for x in row]])
                digest = hashlib.sha256(key.encode()).hexdigest()
                z = np.random.default_rng(int(digest[:12], 16)).standard_normal(1 + len(self.thresholds))
                out[p, s] = base + self.sd_log * (0.8 * z[0] + 0.6 * z[1:])
        return out


def synthetic_trace(
    scene: Scene, engine: str, outdir: Path, csv_path: Path, noise: float, seed: int
) -> tuple[np.ndarray, np.ndarray]:
    """A rig's trace made by the model (a recovery study's "measured" trace): one run of
    `scene` (its packing seed one no design point uses) in `outdir`, its box displacement
    with white sensor noise of sd `noise` x the release amplitude added (seeded by `seed`),
    written as a measured CSV (`t [s],x [m]`, results/measured.py). Returns (t, x)."""
    from damper_analysis.runner import BatchRun, run_batch

    run = run_batch([BatchRun(scene, outdir)], engine)[0]
    if run.trace is None:
        raise RuntimeError(f"the synthetic rig's run failed: {run.error}")
    t = run.trace.table["t"].to_numpy()
    x = run.trace.table["box_x"].to_numpy()
    x = x + np.random.default_rng(seed).normal(0.0, noise * abs(float(x[0])), x.size)
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    lines = ["t [s],x [m]"] + [f"{a:.6f},{b:.6e}" for a, b in zip(t, x)]
    csv_path.write_text("\n".join(lines) + "\n")
    return t, x
