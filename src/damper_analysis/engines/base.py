"""What every engine adapter offers, and the one run skeleton they all follow.

`Engine.run` is a template: check the options -> plan -> start the run directory -> write
the engine's inputs -> execute -> parse into the standard table -> sidecar -> checks ->
write the trace. An adapter fills in the engine-specific steps (`write_inputs`, `execute`,
`parse`) and declares its options once (`Engine.options`), so every engine validates its
options, plans its steps, clears stale results and refuses a blown-up run the same way.

The run directory contract (`RunDirectory`, engines/rundir.py): every check that can
refuse a run (options, the scene on this engine, the step, the packing) runs before the
folder is touched; the folder is locked for the run, refused if it holds files the
package did not write (unless `force`: they are kept), cleared of what its manifest lists
(a previous run's outputs, nothing else), and the run records its exact input as
`run_scene.yaml` (a name that cannot collide with a user's `scene.yaml`) and writes the
sidecar `trace.json` last: a directory holds a result only if it holds `trace.json`.
"""

from __future__ import annotations

import platform
import sys
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any, ClassVar

import pandas as pd

from damper_analysis import __version__
from damper_analysis.engines.rundir import RunDirectory as _Folder
from damper_analysis.model.derived import Derived, stable_derived
from damper_analysis.model.files import disk_full, free_bytes, nearly_full
from damper_analysis.model.packing import Packing, pack
from damper_analysis.model.scene import Effects, Scene, dump_scene
from damper_analysis.results.metrics import METRICS_FILE
from damper_analysis.results.trace import SIDECAR, TABLE, Trace, write_trace

Progress = Callable[[float], None]

RUN_SCENE = "run_scene.yaml"  # the validated scene a run used (materials inlined)


class EngineError(RuntimeError):
    """A failed engine run; the message quotes the engine's error and names its log."""

    def __init__(self, message: str, log: Path | None = None):
        self.log = log
        super().__init__(message + (f"\n  log: {log}" if log else ""))

    @property
    def reason(self) -> str:
        """The message without the log line."""
        return str(self).split("\n  log: ")[0]


class EngineOptionError(ValueError):
    """A run option the engine does not take, or a value it cannot use."""


# --- options -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Option:
    """A run option of an engine: its name, type, default and what it does, and what the
    command line makes of it (cli.py builds its engine flags from these).

    `stage` "input": the option changes the engine's input files (`damper render` takes
    it), "run": only how the engine runs (`damper run` only). `above`: numbers must be
    greater than it; `minimum`: at least it; `maximum`: at most it. `value_of`: the bool option whose flag takes
    this one as its optional value (`--dump [EVERY]` sets dump and dump_interval)."""

    name: str
    kind: type
    default: Any
    help: str
    minimum: float | None = None  # numbers: the smallest allowed value
    above: float | None = None  # numbers: the value must exceed it
    stage: str = "input"
    unit: str = ""  # numbers: the unit the value is in ("s")
    value_of: str | None = None
    maximum: float | None = None  # numbers: at most it

    def check(self, engine: str, value: Any) -> Any:
        if value is None:
            return self.default
        if self.kind is bool:
            if not isinstance(value, bool):
                raise EngineOptionError(f"{engine} option {self.name}: {value!r} is not true/false")
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise EngineOptionError(f"{engine} option {self.name}: {value!r} is not a number")
        if self.kind is int and value != int(value):
            raise EngineOptionError(f"{engine} option {self.name}: {value!r} is not a whole number")
        if self.minimum is not None and value < self.minimum:
            raise EngineOptionError(f"{engine} option {self.name}: {value!r} is below {self.minimum:g}")
        if self.above is not None and not value > self.above:
            raise EngineOptionError(f"{engine} option {self.name}: {value!r} must be above {self.above:g}")
        if self.maximum is not None and value > self.maximum:
            raise EngineOptionError(f"{engine} option {self.name}: {value!r} is above {self.maximum:g}")
        return self.kind(value)


# Processes or threads of one run: YADE given 100,000 OpenMP threads died of SIGSEGV; no
# node this package runs on has more cores than this.
MAX_WORKERS = 1024
TIMEOUT = Option("timeout", float, None, "wall-clock limit of the engine process, s", above=0.0, stage="run", unit="s")
MAX_OVERLAP = Option("max_overlap", bool, False, "add the max_overlap_ratio column (looked for 10x per contact)")
# ParaView files in post/ (results/paraview.py), every engine; nothing is written unless asked
DUMP = Option("dump", bool, False, "ParaView files in post/ (particles .vtp, box .vtp, damper.pvd with the times)")
DUMP_INTERVAL = Option(
    "dump_interval",
    float,
    None,
    "seconds between ParaView frames (default: every row)",
    above=0.0,
    unit="s",
    value_of="dump",
)


# --- capabilities ------------------------------------------------------------------------------


@dataclass(frozen=True)
class LawPart:
    """One part of the contact law (LAMMPS GRANULAR's normal, tangential, rolling
    sub-models) as an engine realizes it: the scene's variants it takes (model/scene.py
    `Scene.law_parts`; "off" where the part can be switched off) and whether it integrates that
    very law (`exact`) or another with the same limits (YADE's incremental tangential
    spring: the history law's in gross sliding, not in partial slip)."""

    variants: tuple[str, ...]
    exact: bool = True
    note: str = ""  # why another variant is not taken (said when a scene asks for one)


@dataclass(frozen=True)
class Capabilities:
    """What an engine can do, declared once (as LAMMPS' granular sub-models declare what
    they need and provide); studies, the command line and the workflow read these, never a
    list of engine names.

    label                how messages name the engine
    effects              the scene effects (model/scene.py `Effects`) it models
    law                  its contact-law parts (LawPart)
    global_damping       the kinds of effects.global_damping it takes (a LawPart: the
                         variants, and why another is not taken)
    tallies_dissipation  every dissipation mechanism tallied on its own, so the energy
                         balance is a real check (False: the contact dissipation is closed
                         by the balance, which then checks only the box)
    native_overlap       max_overlap_ratio in every trace (no run option needed)
    in_process           runs inside this Python process (short runs can share a job)
    """

    label: str
    effects: frozenset[str]
    law: Mapping[str, LawPart]
    global_damping: LawPart = LawPart(("off",))
    tallies_dissipation: bool = True
    native_overlap: bool = False
    in_process: bool = False

    def refusal(self, scene: Scene) -> str | None:
        """What of the scene this engine cannot run (an effect it does not model, a contact
        law variant it does not take), or None."""
        for effect in scene.effects.active():
            if effect not in self.effects:
                return f"does not model {effect.replace('_', ' ')} (effects.{effect}): switch it off"
        kind = scene.effects.global_damping.kind
        if kind not in self.global_damping.variants:
            note = self.global_damping.note
            return f"does not take effects.global_damping.kind {kind!r}{': ' + note if note else ''}"
        for part, variant in scene.law_parts.items():
            taken = self.law.get(part)
            if variant != "off" and (taken is None or variant not in taken.variants):
                why = f": {taken.note}" if taken is not None and taken.note else ""
                return f"does not take contact.{part} {variant!r}{why}"
        return None


# Every scene effect (the fields of model/scene.py Effects: a new effect is in it at once),
# and the Hertz-Mindlin law of LIGGGHTS 3.8 (model hertz, tangential history,
# rolling_friction cdt) that the reference implements too.
EVERY_EFFECT = frozenset(Effects.model_fields)
HERTZ_MINDLIN = {
    "normal": LawPart(("hertz",)),
    "tangential": LawPart(("mindlin", "off")),
    "rolling": LawPart(("cdt", "off")),
}


# --- the plan of one run -------------------------------------------------------------------


@dataclass(frozen=True)
class RunPlan:
    """Everything a run is computed from, resolved once: the scene, its derived numbers
    (the checked time step), the one packing every engine starts from, the options, and
    the steps and rows. A row is written every `output_every` steps from the release;
    `rows` is how many the engine writes (every engine ends with a row at the last step)."""

    scene: Scene
    derived: Derived
    packing: Packing
    options: Mapping[str, Any]
    output_every: int
    rows: int

    @property
    def dt(self) -> float:
        return self.derived.timestep

    @property
    def run_steps(self) -> int:
        return self.derived.steps

    @property
    def settle_steps(self) -> int:
        return self.derived.settle_steps if self.scene.effects.settling else 0


# Option max_overlap: the largest overlap is looked for every k steps, k giving at least
# this many samples per (shortest) Hertz contact, so the peak of a half-sine pulse is
# missed by at most 1 - cos(pi / 20) = 1.2 %. A look costs about a step on LIGGGHTS and
# YADE (a contact pass), hence an option there, not the default.
OVERLAP_SAMPLES_PER_CONTACT = 10


def overlap_every(plan: RunPlan) -> int:
    """Steps between looks for the largest overlap: OVERLAP_SAMPLES_PER_CONTACT per contact."""
    d = plan.derived
    return max(1, int(d.contact_time / (OVERLAP_SAMPLES_PER_CONTACT * d.timestep)))


def dump_every(plan: RunPlan) -> int:
    """Steps between ParaView frames (option dump_interval; default the row interval)."""
    interval = plan.options.get("dump_interval")
    return plan.output_every if interval is None else max(1, round(interval / plan.dt))


def rows_with_last(steps: int, every: int) -> int:
    """Rows at 0, every, 2 every, ... and one more at the last step if it is not on that grid."""
    return steps // every + 1 + (1 if steps % every else 0)


@dataclass
class Execution:
    """What running the engine gave: wall-clock seconds, the log, and (for an in-process
    engine) its result object."""

    seconds: float
    log: Path
    result: Any = None


@dataclass
class Parsed:
    """The engine's output as the standard table, with what the sidecar should say."""

    table: pd.DataFrame
    mappings: dict
    columns_doc: dict
    warnings: list[str] = field(default_factory=list)
    extra: dict = field(default_factory=dict)  # engine-specific sidecar keys (checks, timing, ...)


# --- the run directory ---------------------------------------------------------------------


class RunDirectory(_Folder):
    """A run's folder (engines/rundir.py): the package's outputs of every run, and this
    engine's."""

    COMMON = (TABLE, SIDECAR, TABLE + ".part", SIDECAR + ".part", METRICS_FILE, "metrics.part", RUN_SCENE)

    def __init__(self, path: Path, engine_outputs: tuple[str, ...], *, force: bool = False, keep: tuple[str, ...] = ()):
        super().__init__(path, self.COMMON + tuple(engine_outputs), force=force, keep=keep)

    def finish(self, trace: Trace) -> None:
        """Write the trace, the sidecar last (write_trace renames it into place)."""
        write_trace(self.path, trace)


# --- the sidecar ---------------------------------------------------------------------------


def software_versions(engine_version: str) -> dict:
    """The versions a result depends on: Python, the numerical stack, this package, the engine."""
    out = {"python": platform.python_version(), "damper_analysis": __version__, "engine": engine_version}
    for dist in ("numpy", "numba", "pandas", "pydantic"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:  # pragma: no cover - a dependency is always there
            out[dist] = "not installed"
    out["platform"] = f"{platform.system()} {platform.machine()}"
    out["executable"] = Path(sys.executable).name
    return out


def sidecar(
    plan: RunPlan,
    *,
    engine: str,
    version: str,
    wall_seconds: float,
    parsed: Parsed,
) -> dict:
    """The JSON sidecar every engine writes beside its trace."""
    scene = plan.scene
    mappings = dict(parsed.mappings)
    if scene.contact.damping_constant is not None:
        mappings["contact_damping"] = scene.damping_mapping()
    return {
        "engine": engine,
        "engine_version": version,
        "versions": software_versions(version),
        "scene": scene.name,
        "scene_hash": scene.digest(),
        "dt": plan.dt,
        "steps": plan.run_steps,
        "settle_steps": plan.settle_steps,
        "wall_seconds": wall_seconds,
        "warnings": list(parsed.warnings),
        "mappings": mappings,
        "columns_doc": parsed.columns_doc,
        "options": dict(plan.options),
        **parsed.extra,
    }


# --- checks every run must pass ------------------------------------------------------------


# A run that blew up but finished shows it as energy outside the contacts (kinetic,
# gravitational, box) above what the run held at the release plus what was put in
# (Trace.excess_outside_contacts), not as stored energy, which a row sampled inside a
# contact holds above E(0) in a stable run too (README.md "Hard cases": what was measured).
# The tolerance is the reference solver's own guard, one home.
def energy_growth_tolerance() -> float:
    """The energy-growth guard's tolerance, a fraction (the reference solver's, one home)."""
    from reference_solver.solver import ENERGY_GROWTH_TOLERANCE  # here: numba loads with it

    return ENERGY_GROWTH_TOLERANCE


def energy_growth(trace: Trace) -> str | None:
    """Where the energy outside the contacts first exceeds E(0) + work input by more than
    energy_growth_tolerance() of max(|E(0)|, |work input|), as a message; None if it never does."""
    tolerance = energy_growth_tolerance()
    e, work = trace.mechanical_energy(), trace.work_input()
    scale = max(abs(e[0]), float(abs(work).max()))
    over = trace.excess_outside_contacts() > tolerance * scale
    if not over.any():
        return None
    k = int(over.argmax())
    outside = e[k] - (trace.table["e_contact"].iloc[k] if trace.has("e_contact") else 0.0)
    return (
        f"energy growth at t = {trace.table['t'].iloc[k]:.6g} s: the energy outside the contacts, {outside:.6g} J, "
        f"exceeds E(0) + work input = {e[0] + work[k]:.6g} J by more than {tolerance:.0%}; "
        f"dt = {trace.meta.get('dt', float('nan')):.3g} s is too large"
    )


# --- the engine ----------------------------------------------------------------------------


class Engine(ABC):
    """One DEM engine behind the package's interface (see the module docstring)."""

    name: ClassVar[str]
    capabilities: ClassVar[Capabilities]
    options: ClassVar[tuple[Option, ...]] = ()
    # files and folders the engine writes into a run directory (removed before a run)
    outputs: ClassVar[tuple[str, ...]] = ()

    # -- the steps an adapter provides
    def rows(self, steps: int, every: int) -> int:
        """How many rows the engine writes for a run of `steps` with a row every `every`."""
        return rows_with_last(steps, every)

    @abstractmethod
    def write_inputs(self, plan: RunPlan, outdir: Path) -> Path:
        """Write the engine's input files into outdir; returns the main input."""

    @abstractmethod
    def execute(self, plan: RunPlan, outdir: Path, progress: Progress | None) -> Execution:
        """Run the engine on the written inputs; raises EngineError (naming its log) on failure."""

    @abstractmethod
    def parse(self, plan: RunPlan, outdir: Path, execution: Execution) -> Parsed:
        """The engine's output as the standard table and its sidecar entries."""

    def version(self) -> str:
        return "unknown"

    def installed(self) -> bool:
        """Whether the engine can run here (its program is on PATH; in-process: always)."""
        return True

    def unsupported(self, scene: Scene) -> str | None:
        """Why this engine cannot run a (valid) scene, or None: checked before anything is
        written. From the declaration (Capabilities.refusal); engines.unsupported also
        names the engines that can."""
        why = self.capabilities.refusal(scene)
        return None if why is None else f"the {self.capabilities.label} adapter {why}"

    def cores(self, options: Mapping[str, Any]) -> int:
        """Cores one run of the engine occupies with these options (its ranks or threads)."""
        return 1

    def ranks(self, options: Mapping[str, Any]) -> int:
        """MPI processes of one run with these options (1: not an MPI run)."""
        return 1

    # -- the shared parts
    def check_options(self, options: Mapping[str, Any]) -> dict[str, Any]:
        """The run options with their defaults; an unknown option or a bad value is an
        EngineOptionError naming the allowed ones."""
        declared = {o.name: o for o in self.options}
        unknown = sorted(set(options) - set(declared))
        if unknown:
            allowed = ", ".join(f"{o.name} ({o.help})" for o in self.options) or "none"
            raise EngineOptionError(f"{self.name} takes no option {', '.join(unknown)}; allowed: {allowed}")
        return {name: o.check(self.name, options.get(name)) for name, o in declared.items()}

    def plan(self, scene: Scene, **options: Any) -> RunPlan:
        """The run's plan: options checked, the step checked against the stability limit,
        one packing."""
        opts = self.check_options(options)
        why = self.unsupported(scene)
        if why:
            raise EngineError(why)
        d = stable_derived(scene)
        every = max(1, round(scene.numerics.output_interval / d.timestep))
        return RunPlan(
            scene=scene,
            derived=d,
            packing=pack(scene),
            options=opts,
            output_every=every,
            rows=self.rows(d.steps, every),
        )

    def folder(self, outdir: Path, *, force: bool = False, keep: tuple[str, ...] = ()) -> RunDirectory:
        """The run folder of this engine's runs and renders (engines/rundir.py)."""
        return RunDirectory(outdir, self.outputs, force=force, keep=keep)

    def render(
        self,
        scene: Scene,
        outdir: Path,
        *,
        force: bool = False,
        inputs: tuple = (),
        known: Iterable[str] = (),
        **options: Any,
    ) -> Path:
        """Write the engine's inputs for `scene` into outdir (no run; the folder is claimed
        and cleared as for a run, `known` as in `run`); returns the main input."""
        plan = self.plan(scene, **options)
        with self.folder(outdir, force=force).claimed(inputs, known) as rundir:
            return self.write_inputs(plan, rundir.path)

    def run(
        self,
        scene: Scene,
        outdir: Path,
        *,
        progress: Progress | None = None,
        force: bool = False,
        keep: tuple[str, ...] = (),
        inputs: tuple = (),
        known: Iterable[str] = (),
        **options: Any,
    ) -> Trace:
        """Plan, render, execute, parse, check and write the trace. Raises EngineError on
        failure (keeping the log) and leaves no trace then. Every check that can refuse
        runs in `plan`, before the folder is touched; `force` runs beside files the package
        did not write (kept), `keep` names files the caller writes there itself (a job's
        log), `inputs` the run's input files (never overwritten or cleared), `known` the
        names any engine writes (engines.known_outputs: a folder of a version without
        manifests is the package's for them; this engine's own are always known)."""
        plan = self.plan(scene, **options)
        with self.folder(outdir, force=force, keep=keep).claimed(inputs, known) as rundir:
            try:
                dump_scene(scene, rundir.path / RUN_SCENE)
                self.write_inputs(plan, rundir.path)
                execution = self.execute(plan, rundir.path, progress)
                parsed = self.parse(plan, rundir.path, execution)
                meta = sidecar(
                    plan, engine=self.name, version=self.version(), wall_seconds=execution.seconds, parsed=parsed
                )
                trace = Trace(parsed.table, meta)
                self.check(trace, plan, execution.log)
                rundir.finish(trace)
            except Exception as err:
                if disk_full(err):  # our own writes name their file (model/files.py); else the folder
                    assert isinstance(err, OSError)
                    if err.filename:
                        raise
                    raise OSError(err.errno, err.strerror, str(rundir.path)) from err
                if not nearly_full(rundir.path):
                    raise
                # an engine that met a full disk wrote its output short or failed on it
                raise EngineError(
                    f"disk full: the file system holding {rundir.path} has {free_bytes(rundir.path)} bytes free, and "
                    f"the {self.name} run failed on it (its output cut short); free some space and run again",
                    getattr(err, "log", None),
                ) from err
        return trace

    def check(self, trace: Trace, plan: RunPlan, log: Path) -> None:
        """What every finished run must show: the planned rows, finite values, no energy growth."""
        label = self.capabilities.label
        if len(trace.table) != plan.rows:
            raise EngineError(f"{label} wrote {len(trace.table)} output rows, expected {plan.rows}", log)
        values = trace.table.to_numpy(dtype=float)
        if not pd.notna(values).all() or not (abs(values) < float("inf")).all():
            raise EngineError(f"{label} output has non-finite values (NaN or inf)", log)
        growth = energy_growth(trace)
        if growth:
            raise EngineError(f"{label} run blew up: {growth}", log)
