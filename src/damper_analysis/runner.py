"""One case from scene file to metrics: load and check the scene (before any engine
starts), run the engine, write trace and metrics into the run directory."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from damper_analysis.engines import get_engine
from damper_analysis.engines.base import Progress
from damper_analysis.model.scene import Scene, load_scene
from damper_analysis.results.envelope import locked_bed_references
from damper_analysis.results.metrics import compute_metrics, write_metrics
from damper_analysis.results.trace import Trace


def case_metrics(scene: Scene, trace: Trace, threshold: float | None = None, measure: str | None = None) -> dict:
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
) -> tuple[Trace, dict]:
    """Run a validated scene on an engine (the run directory records it as run_scene.yaml),
    then write its metrics.json; returns the trace and the metrics."""
    trace = get_engine(engine).run(scene, Path(outdir), progress=progress, **options)
    metrics = case_metrics(scene, trace, threshold, measure)
    write_metrics(outdir, metrics)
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
    trace, _ = run_scene(scene, engine, Path(outdir), progress=progress, threshold=threshold, **options)
    return trace
