"""The one validation of a scene before anything is written, shared by `damper check`,
`render`, `run` and the pipeline's planning of every case (common.smk): the scene model
(types, ranges, finite numbers, names, explicit positions), the time step (stability,
output interval, steps) and the packing's room (model.derived.stable_derived, which every
engine's plan runs too), the engine's options and what it cannot model
(Engine.check_options, Engine.unsupported, also in every plan), and a memory ceiling.

The memory estimate is the pipeline's own (damper_analysis.studies.resources.run_mem_mb:
per particle and per output row, measured on each engine); without an engine, the
cheapest engine's. The ceiling is this machine's physical memory, or
DAMPER_MEMORY_LIMIT_GB when set (e.g. to plan on a small login node for large nodes).
"""

from __future__ import annotations

import math
import os

from damper_analysis.engines import ENGINES, get_engine, unsupported
from damper_analysis.model.derived import Derived, stable_derived
from damper_analysis.model.scene import Scene, SceneError
from damper_analysis.studies.resources import neighbour_cells, output_rows, reference_allocation_mb, run_mem_mb

MEMORY_LIMIT_ENV = "DAMPER_MEMORY_LIMIT_GB"


def memory_limit_mb() -> float:
    """The memory a run may need at most, MB (DAMPER_MEMORY_LIMIT_GB, else physical memory)."""
    text = os.environ.get(MEMORY_LIMIT_ENV)
    if text:
        try:
            gb = float(text)
        except ValueError:
            raise SceneError(f"{MEMORY_LIMIT_ENV}={text!r}: must be a number of GB") from None
        if not (gb > 0 and math.isfinite(gb)):  # inf would switch the check off
            raise SceneError(f"{MEMORY_LIMIT_ENV}={text!r}: must be a finite number of GB > 0")
        return gb * 1024
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**20


def memory_estimate_mb(scene: Scene, engine: str | None = None, options: dict | None = None) -> float:
    """Estimated peak memory of one run with these options, MB (the cheapest engine's
    without an engine): the resident estimate with the neighbour grid, or for the reference
    what it allocates at its start if that is more (numpy takes it in one piece)."""
    engines = [engine] if engine else list(ENGINES)

    def need(e: str) -> float:
        mb = float(run_mem_mb(scene, e, ranks=get_engine(e).ranks(options or {})))
        return max(mb, reference_allocation_mb(scene)) if e == "reference" else mb

    return min(need(e) for e in engines)


def check_memory(scene: Scene, engine: str | None = None, options: dict | None = None) -> None:
    need, limit = memory_estimate_mb(scene, engine, options), memory_limit_mb()
    if need > limit:
        who = f"on {engine}" if engine else "on any engine"
        raise SceneError(
            f"the scene needs about {need / 1024:.3g} GB of memory {who} "
            f"({scene.particles.count} spheres, {output_rows(scene)} output rows, "
            f"{_cells(scene, engine)} neighbour-grid cells), above the limit of "
            f"{limit / 1024:.3g} GB (this machine's memory, or {MEMORY_LIMIT_ENV}); "
            "use fewer spheres, fewer output rows (numerics.output_interval) or a smaller box "
            "for the spheres' size"
        )


def _cells(scene: Scene, engine: str | None) -> str:
    counts = {e: neighbour_cells(scene, e) for e in ([engine] if engine else ENGINES)}
    return ", ".join(f"{n:.3g} ({e})" for e, n in counts.items())


def validate(scene: Scene, engine: str | None = None, options: dict | None = None) -> Derived:
    """The derived numbers of a scene that can run (on `engine` with `options`, if given);
    SceneError (or engines.OptionError) naming what is wrong otherwise."""
    options = dict(options or {})
    if engine is not None:
        adapter = get_engine(engine)
        adapter.check_options(options)
        why = unsupported(engine, scene)  # e.g. an effect the engine does not model
        if why:
            raise SceneError(why)
    d = stable_derived(scene)  # arithmetic only (the packing's room is counted, not built)
    check_memory(scene, engine, options)
    return d
