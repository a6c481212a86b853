"""The standard trace: one table per run (SI units) plus a JSON sidecar.

`trace.csv` has one row per output time. Columns (a column an engine or scene cannot
produce is absent, never filled with zeros):

    t, box_x, box_v                      time since release, box displacement and velocity
    f_particles                          x force of the particles on the box at the row's
                                         step, N: the sum of the wall reactions (what a
                                         force cell between box and shaker would read,
                                         less M X''); results.forced fits it
    e_box_kin, e_spring                  box kinetic and spring energy (free box only)
    e_part_kin, e_part_rot, e_part_pot   particle translational, rotational, gravitational
    e_contact                            elastic energy stored in contacts
    e_diss_damper                        cumulative box-damper dissipation
    e_diss_normal, e_diss_tangential     cumulative normal / tangential viscous dissipation
    e_diss_friction, e_diss_rolling      cumulative Coulomb-slip / rolling dissipation
    e_diss_history                       tangential-spring work neither stored nor slipped:
                                         LIGGGHTS' total-form spring F_t = -k_t(delta) s
                                         with k_t changing under load (can be negative)
    e_diss_global_damping                cumulative dissipation of the global damping of the
                                         particles' motion relative to the box
                                         (effects.global_damping; docs/laws.md)
    e_diss_pp, e_diss_pw                 contact dissipation split particle-particle / -wall
    e_diss_total                         all dissipation, including the damper and the
                                         global damping
    e_input                              cumulative work input of a prescribed motion
    max_overlap_ratio                    largest overlap / radius since the previous row

Extensions to docs/design.md's list: f_particles (docs/results/forced/: forced response), e_diss_friction, e_diss_rolling and e_diss_history (YADE
and the reference solver report Coulomb slip apart from tangential damping), e_diss_pp/e_diss_pw
and max_overlap_ratio (stability). The sidecar `trace.json` holds engine, engine_version,
scene name and hash, dt, steps, wall_seconds, warnings and the per-engine parameter
mappings. Both files are written to temporary names and renamed only when complete, the
sidecar last, so a trace without its sidecar is never a result.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from damper_analysis.model.files import write_text

TABLE = "trace.csv"
SIDECAR = "trace.json"

STORED = ["e_box_kin", "e_spring", "e_part_kin", "e_part_rot", "e_part_pot", "e_contact"]
MECHANISMS = [
    "e_diss_damper",
    "e_diss_normal",
    "e_diss_tangential",
    "e_diss_friction",
    "e_diss_rolling",
    "e_diss_history",
    "e_diss_global_damping",
]
COLUMNS = [
    "t",
    "box_x",
    "box_v",
    "f_particles",
    *STORED,
    *MECHANISMS,
    "e_diss_pp",
    "e_diss_pw",
    "e_diss_total",
    "e_input",
    "max_overlap_ratio",
]
REQUIRED_META = ["engine", "engine_version", "scene", "scene_hash", "dt", "steps", "wall_seconds", "warnings"]


@dataclass
class Trace:
    """A run's table and sidecar."""

    table: pd.DataFrame
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        unknown = [c for c in self.table.columns if c not in COLUMNS]
        if unknown:
            raise ValueError(f"trace columns {unknown} are not standard; allowed: {COLUMNS}")
        self.table = self.table[[c for c in COLUMNS if c in self.table.columns]]

    def has(self, column: str) -> bool:
        return column in self.table.columns

    def mechanical_energy(self) -> np.ndarray:
        """Sum of the stored energies the trace has."""
        return self.table[[c for c in STORED if self.has(c)]].sum(axis=1).to_numpy()

    def work_input(self) -> np.ndarray:
        """Cumulative work put in by prescribed motion, J (zeros when nothing drives the box)."""
        return self.table["e_input"].to_numpy() if self.has("e_input") else np.zeros(len(self.table))

    def energy_excess(self) -> np.ndarray:
        """E_mech(t) - E_mech(0) - input(t), J: positive only when a run made energy."""
        e = self.mechanical_energy()
        return e - e[0] - self.work_input()

    def excess_outside_contacts(self) -> np.ndarray:
        """energy_excess() less the energy stored in the contacts at that row, J: how far the
        energy outside the contacts (kinetic, rotational, gravitational, box, spring)
        exceeds E_mech(0) + input. In a stable run it never exceeds zero by more than the
        integration error, however the rows fall: contact energy is >= 0, and what an
        engine's sampling adds inside a contact (velocity Verlet's O(dt^2) energy error,
        or velocities half a step behind the positions in YADE, an O(dt) term) is bounded
        by the energy the contact holds. A blow-up shows here as soon as its energy
        reaches the particles' motion."""
        stored = self.table["e_contact"].to_numpy() if self.has("e_contact") else 0.0
        return self.energy_excess() - stored

    def balance_residual(self) -> np.ndarray:
        """E_mech(t) + dissipated(t) - input(t) - E_mech(0), J (zero for an exact run)."""
        diss = self.table["e_diss_total"].to_numpy() if self.has("e_diss_total") else 0.0
        return self.energy_excess() + diss


# The sidecar's record of the table's bytes: a table edited after the run is refused.
CHECKSUM = "table_sha256"


def table_digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def write_trace(outdir: Path, trace: Trace) -> Path:
    """Write trace.csv and trace.json atomically into outdir; returns the table path."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    missing = [k for k in REQUIRED_META if k not in trace.meta]
    if missing:
        raise ValueError(f"trace sidecar lacks {missing}")
    for name in (SIDECAR, TABLE):  # an old result must not survive a new partial write
        (outdir / name).unlink(missing_ok=True)
    table_tmp = outdir / (TABLE + ".part")
    text = trace.table.to_csv(index=False, float_format="%.17g", lineterminator="\n")
    write_text(table_tmp, text)
    os.replace(table_tmp, outdir / TABLE)
    trace.meta[CHECKSUM] = table_digest(text.encode())  # the metrics copy it: stale ones show
    meta = dict(trace.meta, columns=list(trace.table.columns), rows=len(trace.table))
    side_tmp = outdir / (SIDECAR + ".part")
    write_text(side_tmp, json.dumps(meta, indent=2, sort_keys=True, default=_jsonable))
    os.replace(side_tmp, outdir / SIDECAR)
    return outdir / TABLE


# The run's record of its input, beside the trace (engines.base.RUN_SCENE).
RECORDED_SCENES = ("run_scene.yaml",)


class TraceError(ValueError):
    """A run directory whose trace cannot be trusted; the message names the file and why."""


class NotFinished(TraceError, FileNotFoundError):
    """A run directory without the sidecar that marks a finished run."""


def recorded_scene(outdir: Path) -> Path | None:
    """The run's record of its input scene, if it has one."""
    return next((Path(outdir) / n for n in RECORDED_SCENES if (Path(outdir) / n).is_file()), None)


def read_trace(outdir: Path) -> Trace:
    """The trace of a finished run, checked against its sidecar: a table without its
    sidecar is not a finished run, and one whose rows or columns differ from what the
    sidecar records, that holds NaN or inf, whose bytes are not those the run wrote (the
    sidecar's sha256), or whose run recorded a scene with another hash is refused
    (TraceError naming the file)."""
    outdir = Path(outdir)
    side, table_path = outdir / SIDECAR, outdir / TABLE
    if not side.is_file():
        raise NotFinished(f"no finished run in {outdir} (no {SIDECAR})")
    try:
        meta = json.loads(side.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise TraceError(f"{side}: not a readable JSON sidecar ({err})") from None
    if not isinstance(meta, dict):
        raise TraceError(f"{side}: not a trace sidecar (a JSON object is expected)")
    missing = [k for k in [*REQUIRED_META, "rows", "columns"] if k not in meta]
    if missing:
        raise TraceError(f"{side}: not a trace sidecar (lacks {', '.join(missing)})")
    try:
        data = table_path.read_bytes()
        table = pd.read_csv(io.BytesIO(data))
    except FileNotFoundError:
        raise TraceError(f"{table_path}: missing, but its sidecar {SIDECAR} says the run finished") from None
    except (OSError, UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError) as err:
        raise TraceError(f"{table_path}: not a readable trace table ({str(err).strip().splitlines()[0]})") from None
    if list(table.columns) != list(meta["columns"]):
        raise TraceError(
            f"{table_path}: columns {list(table.columns)} differ from those its sidecar records "
            f"{meta['columns']} (the table is not this run's)"
        )
    if len(table) != meta["rows"]:
        raise TraceError(
            f"{table_path}: {len(table)} rows, its sidecar records {meta['rows']} (truncated, or not this run's)"
        )
    text = [c for c in table.columns if not pd.api.types.is_numeric_dtype(table[c])]
    if text:
        raise TraceError(f"{table_path}: column {text[0]} holds text, not numbers")
    values = table.to_numpy(dtype=float)
    if not np.isfinite(values).all():
        row, col = np.argwhere(~np.isfinite(values))[0]
        raise TraceError(
            f"{table_path}: {values[row, col]} in column {table.columns[col]} at row {row + 1} (t = "
            f"{table['t'].iloc[row]!r} s); a finished run holds finite numbers only"
        )
    # last: the checks above name what is wrong more precisely
    if CHECKSUM in meta and table_digest(data) != meta[CHECKSUM]:  # (sidecars before it: not checked)
        raise TraceError(
            f"{table_path}: its content is not what the run wrote (sha256 {table_digest(data)[:12]}..., the sidecar "
            f"records {str(meta[CHECKSUM])[:12]}...): edited or damaged after the run"
        )
    scene_file = recorded_scene(outdir)
    if scene_file is not None:
        from damper_analysis.model.scene import SceneError, load_scene

        try:
            digest = load_scene(scene_file).digest()
        except SceneError as err:
            raise TraceError(f"{scene_file}: the run's recorded scene cannot be read: {err}") from None
        if digest != meta["scene_hash"]:
            raise TraceError(
                f"{side}: scene hash {meta['scene_hash']} is not that of the run's recorded scene {scene_file} "
                f"({digest}); the trace is from another run"
            )
    try:
        return Trace(table, meta)
    except ValueError as err:
        raise TraceError(f"{table_path}: {err}") from None


def _jsonable(value: object) -> int | float | list | str:
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"not JSON serialisable: {type(value)}")
