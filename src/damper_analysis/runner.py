"""One case from scene file to metrics: load and check the scene (before any engine
starts), run the engine, write trace and metrics into the run directory; and a batch of
such runs (the seeds of a case) in one process, each writing its own ordinary run folder."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from damper_analysis.engines import get_engine, known_outputs
from damper_analysis.engines.base import EngineError, Progress
from damper_analysis.model.scene import Scene, SceneError, load_scene
from damper_analysis.results.envelope import locked_bed_references
from damper_analysis.results.metrics import METRICS_FILE, Metrics, compute_metrics, write_metrics
from damper_analysis.results.trace import Trace


def case_metrics(scene: Scene, trace: Trace, threshold: float | None = None, measure: str | None = None) -> Metrics:
    """Metrics of a trace with what the scene knows about forcing, fill mass and the
    locked-bed references of the envelope's regimes."""
    ex = scene.container.excitation
    forcing = {"frequency": ex.frequency, "amplitude": ex.amplitude} if ex.kind == "harmonic" else None
    driving = {"force": scene.drive[0], "frequency": scene.drive[1]} if scene.drive else None
    return compute_metrics(
        trace,
        threshold,
        fill_mass=scene.particles.total_mass,
        forcing=forcing,
        measure=measure,
        references=locked_bed_references(scene),
        driving=driving,
    )


def run_scene(
    scene: Scene,
    engine: str,
    outdir: Path,
    *,
    progress: Progress | None = None,
    threshold: float | None = None,
    measure: str | None = None,
    **options: Any,
) -> tuple[Trace, Metrics]:
    """Run a validated scene on an engine (the run directory records it as run_scene.yaml),
    then write its metrics.json; returns the trace and the metrics. `options` are the
    engine's, and Engine.run's force, keep and inputs (the run folder's rules)."""
    adapter = get_engine(engine)
    options.setdefault("known", known_outputs())  # an older version's folder (no manifest)
    trace = adapter.run(scene, Path(outdir), progress=progress, **options)
    metrics = case_metrics(scene, trace, threshold, measure)
    write_metrics(outdir, metrics)
    adapter.folder(Path(outdir)).record(METRICS_FILE)
    return trace, metrics


def run_case(
    scene_path: str | Path,
    engine: str,
    outdir: str | Path,
    overrides: dict | None = None,
    *,
    progress: Progress | None = None,
    threshold: float | None = None,
    **options: Any,
) -> Trace:
    """Load a scene with overrides and run it on an engine; writes outdir/run_scene.yaml,
    trace.csv, trace.json and metrics.json. Raises SceneError or EngineError."""
    scene = load_scene(scene_path, overrides)
    options.setdefault("inputs", (scene_path,))
    trace, _ = run_scene(scene, engine, Path(outdir), progress=progress, threshold=threshold, **options)
    return trace


# --- a batch: several runs (the seeds of a case) in one process --------------------------
# A run in a new process pays ~2.4 s before its first step (the package's imports, then the
# reference's compiled kernels loaded from numba's cache); the runs of a batch pay it once,
# as the kernels of one combination of effects are kept in the process. Each run writes
# the ordinary, complete run folder that a single run of its scene writes, and its trace is
# bit-identical to that run's (the solver's state is the run's own; nothing is carried
# from one run to the next but the compiled code).

SEED = "particles.seed"  # the override that places a case's packing


@dataclass
class BatchRun:
    """One run of a batch: its scene, folder and, once run, its trace and metrics, or the
    expected failure that stopped it (whose message names the engine's log)."""

    scene: Scene
    outdir: Path
    trace: Trace | None = None
    metrics: Metrics | None = None
    error: Exception | None = None


def seed_runs(
    scene_path: str | Path,
    seeds: Sequence[int],
    outdir: str | Path,
    overrides: dict | None = None,
    *,
    materials: str | Path | None = None,
) -> list[BatchRun]:
    """The runs of one case for each packing seed, loaded (and so checked) before any runs:
    the scene with `overrides` and particles.seed = seed, into `outdir` with "{seed}"
    replaced by the seed (it must hold "{seed}" when there are several seeds)."""
    pattern = str(outdir)
    overrides = overrides or {}
    if SEED in overrides:
        raise SceneError(f"{SEED}={overrides[SEED]!r} is set and seeds {list(seeds)} are given: give the seeds only")
    if len(seeds) != len(set(seeds)):
        raise SceneError(f"seeds {list(seeds)}: a seed is given twice")
    if len(seeds) > 1 and "{seed}" not in pattern:
        raise SceneError(f"output {pattern!r}: must hold {{seed}} for several seeds (one folder a seed)")
    return [
        BatchRun(
            scene=load_scene(scene_path, {**overrides, SEED: int(seed)}, materials=materials),
            outdir=Path(pattern.replace("{seed}", str(int(seed)))),
        )
        for seed in seeds
    ]


def run_batch(
    runs: Sequence[BatchRun],
    engine: str,
    *,
    progress: Callable[[BatchRun], Progress | None] | None = None,
    threshold: float | None = None,
    measure: str | None = None,
    **options: Any,
) -> list[BatchRun]:
    """Run validated scenes one after the other in this process (run_scene each: the same
    run folder, trace and metrics as a run of its own). An expected failure of one run
    (EngineError: its folder keeps the log and no trace) is kept in its `error` and the
    batch goes on; anything else (a defect, an interruption) stops the batch."""
    for run in runs:
        try:
            run.trace, run.metrics = run_scene(
                run.scene,
                engine,
                run.outdir,
                progress=progress(run) if progress else None,
                threshold=threshold,
                measure=measure,
                **options,
            )
        except EngineError as err:  # (an interruption is no EngineError: it stops the batch)
            run.error = err
    return list(runs)
