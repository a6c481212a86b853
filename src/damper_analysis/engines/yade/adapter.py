"""YADE 2023.02a behind the engine interface: scene -> script -> run -> standard trace.

The script (script.py, from templates/yade/, one piece per effect: effects.py) is run
headless as `yade -n -x script.py` would run it, by the system python3 of the Debian
package (not the venv), but without YADE's TCP Python prompt and XML-RPC server
(engines/yade/headless.py: the launcher run as a module); its rows are read by reader.py. How the scene's contact law is given to YADE:
contact.py; what every other translation is and why: effects.py and the sidecar's
`mappings`.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path
from typing import Any

from damper_analysis.engines import effects as registry
from damper_analysis.engines.base import (
    DUMP,
    DUMP_INTERVAL,
    EVERY_EFFECT,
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
from damper_analysis.engines.process import ProcessEngine
from damper_analysis.engines.yade import steps
from damper_analysis.engines.yade.contact import betan_for_restitution
from damper_analysis.engines.yade.effects import EFFECTS
from damper_analysis.engines.yade.reader import FINAL, RAW, paraview_frames, parse_output, run_report
from damper_analysis.engines.yade.script import SCRIPT, TARGET_VERSION, write_script
from damper_analysis.model.scene import Scene
from damper_analysis.results.paraview import POST

LOG = "yade.log"
NO_SPRINGLESS_LAW = (
    "YADE has no contact law without a tangential spring (the paper's eq. 2 or 4): every Law2 for "
    "spheres in YADE 2023.02a keeps an incremental shear spring (CundallStrack, Mindlin, ViscEl, Luding), "
    "and ViscEl with ks = 0 leaves its viscous shear force uncapped by Coulomb, on a linear normal spring"
)
ANSI = re.compile(r"\x1b\[[0-9;]*m")
# Lines that carry YADE's error: a Python traceback ends with "SomeError: message"; C++
# assertions and fatal log lines name themselves.
ERROR_MARKERS = ("Error:", "FATAL ERROR", "Assertion", "Segmentation fault", "Aborted")
# What the sidecar's columns_doc says beside each column's own line (effects.py).
COLUMNS_DOC = {
    "e_diss_total": "the sum of the tallied dissipation mechanisms",
    "balance_residual": (
        "a real check: every term is measured or tallied on its own, nothing is closed by "
        "the balance. The tallies are second order in dt (Law2's half-step-lagged tallies "
        "plus their mid-step terms); what is left is the leapfrog's own O(dt^2) energy error "
        "at each impact, the sampling of the mid-step terms, and the stored energies sampled "
        "with half-step velocities"
    ),
    "escaped": "0 in a finished run: the script stops at the first row with a particle centre outside the box",
}


HEADLESS = Path(__file__).with_name("headless.py")  # runs the launcher as a module: no servers


def yade_executable() -> str:
    path = shutil.which("yade")
    if path is None:
        raise EngineError("yade is not installed (Debian package `yade`; expected `yade` on PATH)")
    return path


def yade_interpreter(launcher: str) -> str:
    """The Python that YADE's launcher names on its #! line (Debian's python3.11)."""
    try:
        with open(launcher, "rb") as f:
            first = f.readline(4096).decode(errors="replace")
    except OSError as err:
        raise EngineError(f"cannot read YADE's launcher {launcher}: {err.strerror}") from None
    words = first[2:].split() if first.startswith("#!") else []
    if not words:
        raise EngineError(f"YADE's launcher {launcher} is not a Python script (no #! line)")
    return words[1] if Path(words[0]).name == "env" and len(words) > 1 else words[0]


@lru_cache(maxsize=1)
def yade_version() -> str:
    try:
        out = subprocess.run([yade_executable(), "--version"], capture_output=True, text=True, timeout=60).stdout
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    found = re.search(r"Yade version:\s*(\S+)", out)
    return found.group(1) if found else "unknown"


def columns_doc(plan: RunPlan) -> dict[str, str]:
    """Where each column of a YADE trace comes from, for the sidecar: each active effect's
    columns (effects.py), the sum, the balance, and what is absent."""
    doc = {**registry.columns_doc(EFFECTS, plan), **COLUMNS_DOC}
    if not plan.options["max_overlap"]:
        doc["absent"] = "max_overlap_ratio (run option max_overlap)"
    return doc


class YadeEngine(ProcessEngine):
    name = "yade"
    capabilities = Capabilities(
        label="YADE",
        effects=EVERY_EFFECT - {"rolling_resistance"},
        global_damping=LawPart(
            ("off",),
            note="YADE's NewtonIntegrator.damping is Cundall's local damping of the absolute velocity of every dynamic "
            "body (the box too), not of the motion relative to the box, and its LinearDragEngine is F = -6 pi nu r v "
            "(absolute, proportional to the radius, not the mass)",
        ),
        law={
            "normal": LawPart(("hertz",), exact=False),  # clipped at zero force (contact.py)
            # the incremental spring (effects.py); no law without one (LawPart.note)
            "tangential": LawPart(("mindlin", "off"), exact=False, note=NO_SPRINGLESS_LAW),
            "rolling": LawPart(("off",)),
        },
    )
    executable = "yade"
    log_name = LOG
    error_markers = ERROR_MARKERS
    options = (
        Option(
            "threads",
            int,
            1,
            "OpenMP threads (yade -j; -j2 is slower for ~100 spheres)",
            minimum=1,
            maximum=MAX_WORKERS,
            stage="run",
        ),
        TIMEOUT,
        MAX_OVERLAP,
        DUMP,
        DUMP_INTERVAL,
        Option(
            "midstep_every",
            int,
            steps.MIDSTEP_EVERY,
            "steps between samples of the dissipation tallies' mid-step term after the release phase "
            "(1: every step, exact, slow)",
            minimum=1,
        ),
        Option(
            "midstep_release_every",
            int,
            steps.MIDSTEP_RELEASE_EVERY,
            "steps between samples of the mid-step term in the release phase",
            minimum=1,
        ),
        Option(
            "midstep_release_periods",
            float,
            steps.MIDSTEP_RELEASE_PERIODS,
            "box periods of the release phase (its violent impacts need the denser sampling)",
            minimum=0.0,
        ),
        Option(
            "midstep_thin_below",
            float,
            steps.MIDSTEP_THIN_BELOW,
            "fraction of the box's release energy below which the mid-step samples thin out "
            "(interval x fraction E_release / E_box; 0: never, free box only)",
            minimum=0.0,
        ),
        Option(
            "midstep_thin_max",
            int,
            steps.MIDSTEP_THIN_MAX,
            "largest thinned interval of the mid-step samples, in midstep_every",
            minimum=1,
        ),
        Option(
            "sdof_every", int, None, "steps the box spring/damper force is held (default: from the period)", minimum=1
        ),
    )
    outputs = (SCRIPT, RAW, FINAL, LOG, POST)

    def version(self) -> str:
        return yade_version()

    def cores(self, options: Mapping[str, Any]) -> int:
        return int(options.get("threads") or 1)

    def unsupported(self, scene: Scene) -> str | None:
        """The declared refusals, then the clipped law's reach (YADE's Mindlin law cannot give
        a restitution below 0.135): refused before any folder is touched."""
        why = super().unsupported(scene)
        if why is not None:
            return why
        rest = scene.achieved_restitution
        for e in (rest.particle_particle, rest.particle_wall):
            try:
                betan_for_restitution(e)
            except ValueError as err:
                return f"YADE's Mindlin law clips the normal force, so {err}"
        return None

    def write_inputs(self, plan: RunPlan, outdir: Path) -> Path:
        if plan.options["dump"]:
            (Path(outdir) / POST).mkdir(parents=True, exist_ok=True)
        return write_script(plan, outdir)

    def command(self, plan: RunPlan) -> list[str]:
        """`yade -n -x -j N script.py` without YADE's servers: the launcher run as a
        module by its own interpreter."""
        launcher = yade_executable()
        threads = str(plan.options["threads"])
        return [yade_interpreter(launcher), str(HEADLESS), launcher, "-n", "-x", "-j", threads, SCRIPT]

    def progress_of(self, line: str, plan: RunPlan) -> float | None:
        # "PROGRESS settling|run <fraction of the stage>" -> fraction of all steps
        if not line.startswith("PROGRESS "):
            return None
        settle, run = plan.settle_steps, plan.run_steps
        try:
            _, stage, frac = line.split()
            done = float(frac) * (settle if stage == "settling" else run) + (settle if stage == "run" else 0)
        except ValueError:
            return None
        return done / (settle + run)

    def failure(self, err: EngineError, log: Path) -> EngineError:
        """YADE colours its log lines: quote them plain."""
        return EngineError(ANSI.sub("", err.reason), log)

    def parse(self, plan: RunPlan, outdir: Path, execution: Execution) -> Parsed:
        log = execution.log
        table = parse_output(Path(outdir) / RAW, log)
        declared = {c.name for c in registry.columns(EFFECTS, plan)} | {"e_diss_total"}
        if set(table.columns) != declared:
            raise EngineError(
                f"YADE's script wrote the columns {sorted(table.columns)}, its effects declare {sorted(declared)} "
                "(engines/yade/effects.py and the templates disagree)",
                log,
            )
        run_steps, run_seconds, samples = run_report(log)
        version = self.version()
        notes = (
            []
            if version == TARGET_VERSION
            else [f"YADE {version} is not {TARGET_VERSION}, for which the script and its mappings were verified"]
        )
        if plan.options["dump"]:
            paraview_frames(plan, outdir)
        return Parsed(
            table=table,
            mappings=registry.mappings(EFFECTS, plan),
            columns_doc=columns_doc(plan),
            warnings=notes,
            extra={
                "escaped": 0,  # the script stops at the first row with a particle outside the box
                "threads": plan.options["threads"],
                "command": " ".join(self.command(plan)),
                "run_seconds": run_seconds,
                "us_per_step": 1e6 * run_seconds / run_steps,
                "midstep_samples": samples,
            },
        )
