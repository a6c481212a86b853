"""The scene as LIGGGHTS sees it: atom types and their materials, per-type-pair matrices,
the restitution mapping, the simulation domain and the data file of the packing."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from damper_analysis.engines.base import EngineError
from damper_analysis.engines.render import comment_text
from damper_analysis.model.contact_law import law_coefficient
from damper_analysis.model.files import write_text
from damper_analysis.model.packing import Packing
from damper_analysis.model.scene import Scene, required

# LIGGGHTS refuses coefficientRestitution <= 0.05 (src/global_properties.cpp)
LOWEST_RESTITUTION = 0.05


def atom_types(scene: Scene) -> dict:
    """Atom types: one per particle group (1..G), the wall material (G+1), and the ghost atom
    that is the free box (G+2; None for a fixed or driven box)."""
    g = len(scene.particles.groups)
    return {
        "particle_types": list(range(1, g + 1)),
        "wall_type": g + 1,
        "ghost_type": g + 2 if scene.box_motion == "free" else None,
    }


def type_materials(scene: Scene) -> list:
    """The material of every atom type (the ghost takes the wall's: it never touches)."""
    mats = [grp.material for grp in scene.particles.groups] + [scene.container.wall_material]
    if scene.box_motion == "free":
        mats.append(scene.container.wall_material)
    return mats


def pair_matrix(scene: Scene, pp: float, pw: float) -> list[list[float]]:
    """A symmetric per-type-pair matrix: pp between particle types, pw for any pair with the
    wall (or the ghost, whose value is never used)."""
    types = atom_types(scene)
    n = len(type_materials(scene))
    particle = set(types["particle_types"])
    return [[pp if (i in particle and j in particle) else pw for j in range(1, n + 1)] for i in range(1, n + 1)]


def restitution_mapping(scene: Scene) -> dict:
    """coefficientRestitution for LIGGGHTS such that a binary collision achieves the scene's
    restitution (reference_solver.restitution; LIGGGHTS' hertz law with limitForce off)."""
    r = scene.achieved_restitution
    for key in ("particle_particle", "particle_wall"):
        e = getattr(r, key)
        if e <= LOWEST_RESTITUTION:
            raise EngineError(
                f"LIGGGHTS 3.8 takes coefficientRestitution in ({LOWEST_RESTITUTION}, 1] (global_properties.cpp); "
                f"the scene's {key} restitution is {e:.4g}"
                + (" (from contact.damping_constant)" if scene.contact.damping_constant is not None else "")
                + ": run it on the reference engine"
            )
    return {
        "particle_particle": {
            "achieved": r.particle_particle,
            "coefficientRestitution": law_coefficient(r.particle_particle),
        },
        "particle_wall": {"achieved": r.particle_wall, "coefficientRestitution": law_coefficient(r.particle_wall)},
    }


def domain(scene: Scene, margin: float) -> tuple[tuple[float, float], ...]:
    """Simulation-domain bounds that hold the container over its whole excursion."""
    c, ex = scene.container, scene.container.excitation
    lx, ly, lz = c.inner_size
    if scene.box_motion == "free":
        # the box alone cannot swing beyond its initial energy; the fill can lend it some
        # of its own (kinetic, potential), hence the factor
        mass, stiffness = required(c.mass, "container.mass"), required(c.stiffness, "container.stiffness")
        reach = 1.5 * math.sqrt(ex.x0**2 + mass * ex.v0**2 / stiffness)
        lo_x, hi_x = -reach, reach
    elif scene.box_motion == "harmonic":
        amplitude = required(ex.amplitude, "container.excitation.amplitude")
        lo_x, hi_x = -amplitude, amplitude
    else:
        lo_x = hi_x = ex.x0
    return (
        (lo_x - lx / 2 - margin, hi_x + lx / 2 + margin),
        (-ly / 2 - margin, ly / 2 + margin),
        (-margin, lz + margin),
    )


def write_data(path: Path, scene: Scene, pk: Packing, margin: float) -> Path:
    """The LIGGGHTS data file: every particle of the packing (atom_style granular:
    id type diameter density x y z), plus the ghost atom of a free box (mass M)."""
    types = atom_types(scene)
    groups = scene.particles.groups
    ghost = types["ghost_type"]
    n = pk.n + (1 if ghost else 0)
    bounds = domain(scene, margin)
    lines = [
        f"LIGGGHTS data file for scene {comment_text(scene.name)} (damper_analysis), SI units",
        "",
        f"{n} atoms",
        f"{len(type_materials(scene))} atom types",
        "",
    ]
    for (lo, hi), ax in zip(bounds, "xyz"):
        lines.append(f"{lo:.17g} {hi:.17g} {ax}lo {ax}hi")
    lines += ["", "Atoms", ""]
    for i in range(pk.n):
        x, y, z = pk.pos[i]
        rho = groups[pk.group[i]].material.density
        lines.append(
            f"{i + 1} {types['particle_types'][pk.group[i]]} {2 * pk.radius[i]:.17g} {rho:.17g} "
            f"{x:.17g} {y:.17g} {z:.17g}"
        )
    if ghost:
        # The box as a point mass: a small sphere (it touches nothing) of density M / volume.
        r = float(pk.radius.min())
        rho = required(scene.container.mass, "container.mass") / (4.0 / 3.0 * math.pi * r**3)
        lz = scene.container.inner_size[2]
        lines.append(f"{pk.n + 1} {ghost} {2 * r:.17g} {rho:.17g} {scene.container.excitation.x0:.17g} 0 {lz / 2:.17g}")
    if np.any(pk.vel) or np.any(pk.omega):
        lines += ["", "Velocities", ""]
        for i in range(pk.n):
            v, w = pk.vel[i], pk.omega[i]
            lines.append(f"{i + 1} {v[0]:.17g} {v[1]:.17g} {v[2]:.17g} {w[0]:.17g} {w[1]:.17g} {w[2]:.17g}")
        if ghost:
            lines.append(f"{pk.n + 1} 0 0 0 0 0 0")
    write_text(path, "\n".join(lines) + "\n")
    return path
