"""Reading LIGGGHTS' output into the standard trace.

LIGGGHTS reports no dissipated energy, so the trace is built as follows and the sidecar
says which column is which:

- measured at each output row: box_x, box_v, e_box_kin, e_spring, e_part_kin, e_part_rot,
  e_part_pot, and e_contact (Hertz normal energy 8/15 Y* sqrt(R*) delta^(5/2) plus, with
  friction, the tangential spring energy 1/2 k_t |s|^2, k_t = 8 G* sqrt(R* delta), from the
  contact overlaps and shear histories LIGGGHTS dumps at that row);
- measured every step and integrated in time: the damper's dissipation (C V^2), the work
  the particles do on a free box (F_px V) and, for harmonic forcing, the work the box does on
  the particles (e_input);
- closed by the balance: the contact dissipation (all normal, tangential, friction and
  rolling losses together, plus any integration error) = work of the walls on the
  particles - change of the particles' kinetic, rotational, gravitational and contact
  energy. e_diss_total = contact dissipation + damper dissipation.

So `Trace.balance_residual()` of a free-box run is exactly the box's own balance
E_box + E_spring + W_damper - W_particles_on_box - E_box(0): it checks the coupling (the
box really receives the force the particles feel, the mesh really follows the box), not
the contacts. For a fixed or driven box it is zero by construction. The contact side is
checked by the sidecar's `checks.contact_dissipation_min_step` (dissipation must not
decrease) and by the conservative scene (e = 1, no friction: dissipation ~ 0).
"""

from __future__ import annotations

import re
from collections import Counter
from pathlib import Path

import numpy as np
import pandas as pd

from damper_analysis.engines import effects as registry
from damper_analysis.engines.base import EngineError, RunPlan
from damper_analysis.engines.liggghts.deck import CONTACTS_LAST, CONTACTS_PP, CONTACTS_PW, FINAL, ROWS
from damper_analysis.engines.liggghts.effects import EFFECTS, OVERLAP, max_overlap_doc, time_integral
from damper_analysis.model.contact_law import pair
from damper_analysis.model.packing import Packing
from damper_analysis.model.scene import Scene

STORED = ("e_box_kin", "e_spring", "e_part_kin", "e_part_rot", "e_part_pot", "e_contact")


def read_rows(path: Path) -> pd.DataFrame:
    """The rows file the deck writes: a '# name ...' header, then one row per output step."""
    if not path.is_file():
        raise FileNotFoundError(path)
    lines = path.read_text().splitlines()
    names = lines[0].lstrip("#").split()
    data = [line.split() for line in lines[1:] if line.strip() and not line.startswith("#")]
    table = pd.DataFrame(np.array(data, dtype=float).reshape(-1, len(names)), columns=names)
    return table.drop_duplicates(subset="step_now", keep="last").reset_index(drop=True)


def read_local_dump(path: Path) -> dict[int, np.ndarray]:
    """A LAMMPS `dump local` file as {step: array of rows}."""
    out: dict[int, np.ndarray] = {}
    if not path.is_file():
        return out
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            j = i + 4
            while not lines[j].startswith("ITEM: ENTRIES"):
                j += 1
            ncol = len(lines[j].split()) - 2  # "ITEM: ENTRIES c_1 c_2 ..."
            rows = [ln.split() for ln in lines[j + 1 : j + 1 + n]]
            out[step] = np.array(rows, dtype=float).reshape(n, ncol)
            i = j + 1 + n
        else:
            i += 1
    return out


def read_particle_dump(path: Path) -> list[tuple[int, np.ndarray]]:
    """A LAMMPS `dump custom` file as [(step, rows sorted by id)] (columns as written)."""
    frames = []
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[i + 1]), int(lines[i + 3])
            j = next(k for k in range(i + 4, len(lines)) if lines[k].startswith("ITEM: ATOMS"))
            rows = np.array([ln.split() for ln in lines[j + 1 : j + 1 + n]], dtype=float).reshape(n, -1)
            frames.append((step, rows[np.argsort(rows[:, 0])]))
            i = j + 1 + n
        else:
            i += 1
    return frames


def read_overlap_max(path: Path) -> dict[int, float]:
    """The overlap file of fix ave/histo (overlap.j2) as {row step: largest overlap delta
    in the window ending there, m}; a window without contacts gives 0."""
    out: dict[int, float] = {}
    for line in path.read_text().splitlines():
        fields = line.split()
        if len(fields) == 6 and not line.startswith("#"):  # step bins count missing min max
            out[int(fields[0])] = max(float(fields[5]), 0.0)
    return out


def contact_energy(scene: Scene, pk: Packing, pp: np.ndarray, pw: np.ndarray) -> tuple[float, float]:
    """Elastic energy stored in the contacts of one dump (J), and the largest overlap over
    the particle radius. Hertz normal: 8/15 Y* sqrt(R*) delta^(5/2) (the integral of
    4/3 Y* sqrt(R*) delta^(3/2)); tangential spring (friction on): 1/2 k_t |s|^2 with
    k_t = 8 G* sqrt(R* delta) (LIGGGHTS normal_model_hertz.h, tangential_model_history.h);
    a law without a spring (`tangential no_history`) stores nothing tangential."""
    friction = scene.shear_history
    groups = scene.particles.groups
    wall = scene.container.wall_material
    energy, ratio = 0.0, 0.0
    for row in pp:
        i, j = int(row[0]) - 1, int(row[1]) - 1
        delta = max(float(row[-1]), 0.0)
        p = pair("pp", groups[pk.group[i]].material, pk.radius[i], groups[pk.group[j]].material, pk.radius[j])
        energy += p.normal_energy(delta)
        if friction:
            energy += p.tangential_energy(delta, float(np.dot(row[3:6], row[3:6])))
        ratio = max(ratio, delta / min(pk.radius[i], pk.radius[j]))
    for row in pw:
        i = int(row[2]) - 1
        delta = max(float(row[-1]), 0.0)
        p = pair("pw", groups[pk.group[i]].material, pk.radius[i], wall)
        energy += p.normal_energy(delta)
        if friction:
            energy += p.tangential_energy(delta, float(np.dot(row[3:6], row[3:6])))
        ratio = max(ratio, delta / pk.radius[i])
    return energy, ratio


def warnings(log: Path) -> list[str]:
    """LIGGGHTS' warnings, each distinct message once with its count (numbers masked for
    the grouping; the first occurrence is quoted)."""
    counts: Counter = Counter()
    first: dict[str, str] = {}
    text = log.read_text(errors="replace") if log.is_file() else ""
    for line in text.splitlines():
        if "WARNING" in line:
            key = re.sub(r"[-+]?\d[\d.eE+-]*", "#", line.strip())
            counts[key] += 1
            first.setdefault(key, line.strip())
    dangerous = re.findall(r"Dangerous builds = (\d+)", text)
    out = [f"{first[k]}" + (f" (x{counts[k]})" if counts[k] > 1 else "") for k in counts]
    if any(int(x) > 0 for x in dangerous):
        out.append(f"LIGGGHTS reported dangerous neighbor-list builds: {', '.join(dangerous)}")
    return out


def loop_seconds_per_step(log: Path) -> float | None:
    """Wall seconds per step of the last run in the log ('Loop time of X on P procs for S steps')."""
    found = re.findall(r"Loop time of ([\d.eE+-]+) on \d+ procs for (\d+) steps", log.read_text(errors="replace"))
    if not found:
        return None
    seconds, steps = found[-1]
    return float(seconds) / int(steps) if int(steps) else None


def escaped(scene: Scene, final: Path, box_x: float) -> int:
    """Particles whose centre is outside the container's inner region at the end."""
    if not final.is_file():
        return 0
    lines = final.read_text().splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith("ITEM: ATOMS")) + 1
    xyz = np.array([ln.split()[2:5] for ln in lines[start:] if ln.strip()], dtype=float).reshape(-1, 3)
    lx, ly, lz = scene.container.inner_size
    inside = (
        (np.abs(xyz[:, 0] - box_x) <= lx / 2) & (np.abs(xyz[:, 1]) <= ly / 2) & (xyz[:, 2] >= 0) & (xyz[:, 2] <= lz)
    )
    return int(np.count_nonzero(~inside))


def build_trace(plan: RunPlan, outdir: Path, log: Path) -> tuple[pd.DataFrame, dict, dict]:
    """The standard table from the deck's rows and contact dumps (each effect that is on
    adds its columns, effects.py), the run's checks, and the columns' doc."""
    scene, pk, dt = plan.scene, plan.packing, plan.dt
    outdir = Path(outdir)
    rows = read_rows(outdir / ROWS)
    if not np.all(np.isfinite(rows.to_numpy())):
        bad = rows[~np.isfinite(rows.to_numpy()).all(axis=1)]
        raise EngineError(f"LIGGGHTS output has non-finite values (NaN) from t = {bad['t'].iloc[0]:g} s", log)
    lost = rows["n_particles"].to_numpy() != pk.n
    if lost.any():
        first = rows[lost].iloc[0]
        raise EngineError(
            f"escape: LIGGGHTS lost particles: {int(first['n_particles'])} of {pk.n} left at "
            f"t = {first['t']:g} s (outside the simulation domain)",
            log,
        )
    n = rows["step_now"].to_numpy()
    # the running means must be over steps 0..n: mean of the step numbers = n / 2
    if not np.allclose(rows["a_step_now"].to_numpy()[1:], n[1:] / 2, rtol=1e-9, atol=1e-6):
        raise EngineError("unexpected sampling of the per-step work integrals (fix ave/time)", log)
    # the contacts of each row; those of a last row off the grid come from their own files
    pp, pw = (
        {**read_local_dump(outdir / CONTACTS_LAST[name]), **read_local_dump(outdir / name)}
        for name in (CONTACTS_PP, CONTACTS_PW)
    )
    e_contact, overlap = np.zeros(len(rows)), np.zeros(len(rows))
    empty = np.zeros((0, 7))
    for k, step in enumerate(n.astype(int)):
        e_contact[k], overlap[k] = contact_energy(scene, pk, pp.get(step, empty), pw.get(step, empty))

    table = pd.DataFrame({"t": rows["t"], "box_v": rows["box_v"]})
    table["e_part_kin"] = rows["e_part_kin"]
    table["e_part_rot"] = rows["e_part_rot"]
    table["e_contact"] = e_contact
    doc = {
        "t": "measured",
        "box_v": "the ghost atom's velocity" if scene.box_motion == "free" else "the prescribed or zero mesh velocity",
        "e_part_kin": "measured (compute ke)",
        "e_part_rot": "measured (compute erotate/sphere)",
        "e_contact": "from the contact overlaps/shear dumped at each row (Hertz normal + tangential spring)",
    }
    for col in registry.columns(EFFECTS, plan):
        table[col.name] = col.value(rows, plan)
    doc.update(registry.columns_doc(EFFECTS, plan))
    if plan.options["max_overlap"]:
        # delta over the smallest radius: exact for one size, an upper bound otherwise
        # (min(r_i, r_j) >= the smallest); the row's own dump (exact pair radii) as well,
        # and alone at the release and at a last row off the grid, where no window ends
        window = read_overlap_max(outdir / OVERLAP)
        r_min = float(pk.radius.min())
        table["max_overlap_ratio"] = np.maximum(overlap, [window.get(int(step), 0.0) / r_min for step in n])
        doc["max_overlap_ratio"] = max_overlap_doc(plan)

    particles = (
        table[[c for c in ("e_part_kin", "e_part_rot", "e_part_pot", "e_contact") if c in table]].sum(axis=1).to_numpy()
    )
    checks: dict = {"max_overlap_ratio_sampled": float(overlap.max())}
    motion = scene.box_motion
    if motion == "free":
        w_on_box = time_integral(rows, "p_box", dt)
        walls_on_particles = -w_on_box
        checks["mesh_follows_box_max_error"] = float(np.max(np.abs(rows["mesh_x"] - rows["box_x"])))
    elif motion == "harmonic":
        walls_on_particles = table["e_input"].to_numpy()
    else:
        walls_on_particles = np.zeros(len(rows))
    contact_diss = walls_on_particles - (particles - particles[0])
    total = contact_diss.copy()
    if "e_diss_global_damping" in table:
        # the balance closed above holds the global damping's loss too (its reaction is in
        # the work on the box): the contacts' share is the rest
        contact_diss = contact_diss - table["e_diss_global_damping"].to_numpy()
    if "e_diss_damper" in table:
        total += table["e_diss_damper"].to_numpy()
    table["e_diss_total"] = total
    doc["e_diss_total"] = (
        "closed by the balance: damper dissipation + contact dissipation, the latter = work of the walls on the "
        "particles - change of particle kinetic, rotational, gravitational and contact energy (includes "
        "integration error)"
    ) + (
        "; it holds the global damping's loss, whose work on the box is in that of the walls"
        if "e_diss_global_damping" in table
        else ""
    )
    checks["initial_energy"] = float(table[[c for c in STORED if c in table]].iloc[0].sum())
    checks["contact_dissipation_final"] = float(contact_diss[-1])
    checks["contact_dissipation_min_step"] = float(np.min(np.diff(contact_diss))) if len(rows) > 1 else 0.0
    if motion == "free":
        box = (table["e_box_kin"] + table["e_spring"]).to_numpy()
        damper = table["e_diss_damper"].to_numpy() if "e_diss_damper" in table else 0.0
        drive = table["e_input"].to_numpy() if "e_input" in table else 0.0
        checks["box_balance_residual_max"] = float(np.max(np.abs(box - box[0] + damper - w_on_box - drive)))
        doc["balance_residual"] = (
            "the box's own energy balance E_box + E_spring + W_damper - W_particles_on_box - W_drive (all measured): checks "
            "the two-way coupling, not the contacts"
        )
    else:
        doc["balance_residual"] = "zero by construction (no measured box balance for a fixed or driven box)"
    absent = "e_diss_normal, e_diss_tangential, e_diss_friction, e_diss_rolling, e_diss_pp, e_diss_pw"
    doc["absent"] = absent + " (LIGGGHTS-PUBLIC reports no per-mechanism dissipation)"
    if not plan.options["max_overlap"]:
        doc["absent"] += (
            ", max_overlap_ratio (run option max_overlap; without it only sampled at rows: "
            "checks.max_overlap_ratio_sampled)"
        )
    checks["escaped"] = escaped(scene, outdir / FINAL, float(table["box_x"].iloc[-1]))
    return table, checks, doc
