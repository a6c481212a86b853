"""LIGGGHTS 3.8.0 behind the engine interface: scene -> deck + mesh + data file -> run -> trace.

The deck (templates/liggghts/, one include per effect) uses Hertz-Mindlin contacts
(`model hertz`, `tangential history` with friction), the container as an STL mesh
(`fix mesh/surface/stress` + `fix wall/gran`) and the particles of the run plan's packing
from a data file. A free box is two-way coupled through a ghost atom of mass M (see
box_free.j2). How the trace is built from what LIGGGHTS writes: reader.py.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from collections.abc import Mapping
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from damper_analysis.engines import effects as registry
from damper_analysis.engines.base import (
    DUMP,
    DUMP_INTERVAL,
    EVERY_EFFECT,
    HERTZ_MINDLIN,
    MAX_OVERLAP,
    MAX_WORKERS,
    TIMEOUT,
    Capabilities,
    EngineError,
    Execution,
    LawPart,
    Option,
    Parsed,
    RunPlan,
)
from damper_analysis.engines.liggghts.deck import (
    CONTACTS_LAST,
    CONTACTS_PP,
    CONTACTS_PW,
    DATA,
    DECK,
    FINAL,
    MESH,
    ROWS,
    write_deck,
)
from damper_analysis.engines.liggghts.effects import EFFECTS, OVERLAP, PARTICLES_DUMP, POST
from damper_analysis.engines.liggghts.reader import build_trace, loop_seconds_per_step, read_particle_dump, warnings
from damper_analysis.engines.liggghts.types import restitution_mapping
from damper_analysis.engines.private_network import available, isolated
from damper_analysis.engines.process import ProcessEngine, engine_environment
from damper_analysis.model.scene import Scene
from damper_analysis.results.paraview import Frame, write_paraview

LOG = "liggghts.log"
EXECUTABLE = "liggghts"
ERROR_MARKERS = ("ERROR",)
# LIGGGHTS errors that only a blow-up causes: the simulation domain holds the container
# over 1.5 x the reach of its initial energy (types.domain), plus a margin.
BLOW_UP_ERRORS = {
    "Lost atoms": "escape: particles left the simulation domain around the container",
    "Mesh elements have been lost": "energy growth: the container swung out of the simulation domain, "
    "beyond 1.5 x the reach of its initial energy",
}


# OpenMPI listens on no port for a single process: the ranks of one node talk over shared
# memory (no TCP transport, which listens on ports 1024+ of every interface), and a single
# rank runs without the daemon (`orted`) it would otherwise start, which listens too.
QUIET_MPI = {"OMPI_MCA_btl": "self,vader", "OMPI_MCA_ess_singleton_isolated": "1"}


def liggghts_environment() -> dict[str, str]:
    """The environment LIGGGHTS runs in: engine_environment() with QUIET_MPI."""
    return {**engine_environment(), **QUIET_MPI}


@cache
def liggghts_version() -> str:
    exe = shutil.which(EXECUTABLE)
    if exe is None:
        return "not installed"
    try:
        # -log none, in a scratch folder: the probe leaves no log.liggghts anywhere
        with tempfile.TemporaryDirectory() as scratch:
            out = subprocess.run(
                [exe, "-h", "-log", "none"],
                capture_output=True,
                text=True,
                timeout=30,
                env=liggghts_environment(),
                cwd=scratch,
                stdin=subprocess.DEVNULL,
            ).stdout
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    m = re.search(r"LIGGGHTS \(Version ([^,)]+)", out)
    return m.group(1) if m else "unknown"


def mappings(plan: RunPlan) -> dict:
    """Every scene -> LIGGGHTS translation that is not one-to-one, for the sidecar: each
    active effect's note (effects.py)."""
    return registry.mappings(EFFECTS, plan)


def paraview_frames(plan: RunPlan, outdir: Path, table: pd.DataFrame) -> Path:
    """post/damper.pvd and its frames from the deck's particle dump (dump.j2): time =
    step x dt from the release; the box at the trace's X interpolated to that time."""
    frames = []
    for step, rows in read_particle_dump(Path(outdir) / POST / PARTICLES_DUMP):
        t = step * plan.dt
        box_x = float(np.interp(t, table["t"].to_numpy(), table["box_x"].to_numpy()))
        frames.append(Frame(t, rows[:, 1:4], rows[:, 10], rows[:, 4:7], rows[:, 7:10], box_x))
    return write_paraview(outdir, frames, plan.scene.container.inner_size)


class LiggghtsEngine(ProcessEngine):
    name = "liggghts"
    capabilities = Capabilities(
        label="LIGGGHTS",
        effects=EVERY_EFFECT,
        # viscous: fix addforce of an atom-style variable (templates/liggghts/global_damping.j2)
        global_damping=LawPart(
            ("off", "viscous"),
            note="LIGGGHTS 3.8 has no local (Cundall) damping (LAMMPS' later `fix damping/cundall` is not in 3.8), and "
            "a fix addforce of -alpha_l |f| sign(v - v_box) would read the force before the walls' part of the same "
            "step (their fix adds it in post_force too)",
        ),
        # model hertz, tangential history | no_history, rolling_friction cdt (effects.py LAW_PARTS)
        law={
            **HERTZ_MINDLIN,
            "tangential": LawPart(
                ("mindlin", "coulomb", "off"),
                note="its `tangential no_history` takes eq. 2 (coulomb) only: its viscous coefficient is the Hertz "
                "model's gamma_t (~ delta^1/4, set by the restitution and G*), not the scene's gamma_s sqrt(delta) "
                "of eq. 4, and LIGGGHTS' 0 <= nu <= 0.5 leaves G* no room to match it",
            ),
        },
        tallies_dissipation=False,  # the contact dissipation is closed by the balance (reader.py)
    )
    executable = EXECUTABLE
    log_name = LOG
    error_markers = ERROR_MARKERS
    options = (
        Option("mpi", int, 1, "MPI processes (mpirun -np N)", minimum=1, maximum=MAX_WORKERS, stage="run"),
        DUMP,
        DUMP_INTERVAL,
        Option("static_mesh", bool, False, "diagnostic deck whose mesh does not follow the box (not physical)"),
        TIMEOUT,
        MAX_OVERLAP,
    )
    outputs = (DECK, DATA, MESH, ROWS, CONTACTS_PP, CONTACTS_PW, *CONTACTS_LAST.values(), FINAL, OVERLAP, LOG, POST)

    def unsupported(self, scene: Scene) -> str | None:
        """The declared refusals, then LIGGGHTS' range of coefficientRestitution: refused
        before any folder is touched."""
        why = super().unsupported(scene)
        if why is not None:
            return why
        if scene.effects.global_damping.on and scene.box_motion == "harmonic":
            return (
                "does not take effects.global_damping with a prescribed (harmonic) box: the deck's work input is the "
                "walls' push only, not the damping's reaction (not built)"
            )
        try:
            restitution_mapping(scene)
        except EngineError as err:
            return err.reason
        return None

    def version(self) -> str:
        return liggghts_version()

    def environment(self) -> dict[str, str]:
        return liggghts_environment()

    def write_inputs(self, plan: RunPlan, outdir: Path) -> Path:
        return write_deck(plan, outdir)

    def cores(self, options: Mapping[str, Any]) -> int:
        return self.ranks(options)

    def ranks(self, options: Mapping[str, Any]) -> int:
        return int(options.get("mpi") or 1)

    def command(self, plan: RunPlan) -> list[str]:
        """The LIGGGHTS command line; with N ranks, `mpirun -np N` on this node, in a network
        namespace of its own where this machine allows one (engines/private_network.py:
        OpenMPI's runtime listens on every interface while it runs)."""
        cmd = [EXECUTABLE, "-in", DECK, "-log", "none", "-echo", "screen", "-nocite"]
        if plan.options["mpi"] > 1:
            cmd = ["mpirun", "--allow-run-as-root", "-np", str(plan.options["mpi"]), *cmd]
            if shutil.which("mpirun") is not None:  # else run_logged says that mpirun is missing
                cmd = isolated(cmd)[0]
        return cmd

    def progress_of(self, line: str, plan: RunPlan) -> float | None:
        # fix print in output.j2: "damper_progress <t>"
        if line.startswith("damper_progress "):
            try:
                return float(line.split()[1]) / plan.scene.numerics.duration
            except ValueError:
                return None
        return None

    def failure(self, err: EngineError, log: Path) -> EngineError:
        """A blow-up that LIGGGHTS itself detects is named as one."""
        blow_up = next((what for marker, what in BLOW_UP_ERRORS.items() if marker in err.reason), None)
        return err if blow_up is None else EngineError(f"LIGGGHTS run blew up: {blow_up}; {err.reason}", log)

    def parse(self, plan: RunPlan, outdir: Path, execution: Execution) -> Parsed:
        log = execution.log
        try:
            table, checks, doc = build_trace(plan, outdir, log)
        except (FileNotFoundError, ValueError, IndexError) as err:
            raise EngineError(f"LIGGGHTS finished but its output cannot be read: {err}", log) from None
        if checks["escaped"]:
            raise EngineError(
                f"escape: {checks['escaped']} particles left the container (centre outside the walls) "
                "during the LIGGGHTS run",
                log,
            )
        notes = warnings(log)
        if plan.options["mpi"] > 1 and not available():
            notes.append(
                "mpirun ran in the machine's network namespace (no private one here: unshare --net failed): "
                "OpenMPI's runtime listened on a TCP port of every interface while the run lasted"
            )
        if plan.options["static_mesh"]:
            notes.append("diagnostic deck (static_mesh): the mesh did not follow the box; not a physical result")
        if plan.options["dump"]:
            paraview_frames(plan, outdir, table)
        per_step = loop_seconds_per_step(log)
        return Parsed(
            table=table,
            mappings=mappings(plan),
            columns_doc=doc,
            warnings=notes,
            extra={
                "checks": checks,
                "escaped": checks["escaped"],
                "mpi": plan.options["mpi"],
                "command": " ".join(self.command(plan)),
                "us_per_step": None if per_step is None else 1e6 * per_step,
                "files": {"deck": DECK, "log": LOG, "mesh": MESH, "data": DATA},
            },
        )
