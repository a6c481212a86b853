"""Engine adapters, by name: reference (in-house DEM), liggghts, yade."""

from __future__ import annotations

from importlib import import_module

from damper_analysis.engines.base import Engine, EngineError, EngineOptionError, RunDirectory
from damper_analysis.engines.rundir import RunFolderError
from damper_analysis.model.scene import Scene

ENGINES = {
    "reference": ("damper_analysis.engines.reference", "ReferenceEngine"),
    "liggghts": ("damper_analysis.engines.liggghts.adapter", "LiggghtsEngine"),
    "yade": ("damper_analysis.engines.yade.adapter", "YadeEngine"),
}

OptionError = EngineOptionError  # an unknown engine, an option it does not take, a bad value


def get_engine(name: str) -> Engine:
    """The adapter for an engine name; a clear error for an unknown one."""
    if name not in ENGINES:
        raise EngineOptionError(f"unknown engine {name!r}; allowed: {', '.join(ENGINES)}")
    module, cls = ENGINES[name]
    return getattr(import_module(module), cls)()


def unsupported(name: str, scene: Scene) -> str | None:
    """Why engine `name` cannot run a (valid) scene (Engine.unsupported), naming the
    registered engines that can; None if it can."""
    why = get_engine(name).unsupported(scene)
    if why is None:
        return None
    able = [get_engine(n).capabilities.label for n in ENGINES if get_engine(n).unsupported(scene) is None]
    return why + (f"; or run it on the {' or '.join(able)}" if able else "")


def known_outputs() -> set[str]:
    """What any engine writes into a run folder (a folder of a version without manifests
    is the package's for these names: Engine.run's `known`)."""
    return {*RunDirectory.COMMON, *(o for name in ENGINES for o in get_engine(name).outputs)}


def check_options(name: str, options: dict) -> dict:
    """The engine's options with their defaults; EngineOptionError for an option it does
    not take or a value it cannot use (Engine.check_options), before anything is written."""
    return get_engine(name).check_options(options)


__all__ = [
    "ENGINES",
    "Engine",
    "EngineError",
    "EngineOptionError",
    "OptionError",
    "RunFolderError",
    "check_options",
    "get_engine",
    "known_outputs",
    "unsupported",
]
