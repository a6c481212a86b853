"""The container as a closed triangulated box, written as ASCII STL (for LIGGGHTS meshes).

The box is the scene's inner region at zero displacement: x in [-Lx/2, Lx/2],
y in [-Ly/2, Ly/2], z in [0, Lz] (the geometry convention of `scene.py`); an engine deck
moves it to the box's initial displacement. Six faces of two triangles each; every
triangle is wound counter-clockwise seen from inside, so its right-hand normal (also
written in the `facet normal` line) points into the box, towards the particles.
"""

from __future__ import annotations

from pathlib import Path

from damper_analysis.model.files import write_text

Vec = tuple[float, float, float]


def box_faces(inner_size: tuple[float, float, float]) -> list[tuple[Vec, Vec, Vec, Vec]]:
    """The 12 triangles of the closed box as (normal, a, b, c), normals pointing inwards."""
    lx, ly, lz = inner_size
    xs, ys, zs = (-lx / 2, lx / 2), (-ly / 2, ly / 2), (0.0, lz)

    def p(i: int, j: int, k: int) -> Vec:
        return (xs[i], ys[j], zs[k])

    # Each face as a quad (a, b, c, d), counter-clockwise seen from inside the box.
    quads = [
        ((0.0, 0.0, 1.0), p(0, 0, 0), p(1, 0, 0), p(1, 1, 0), p(0, 1, 0)),  # floor z = 0
        ((0.0, 0.0, -1.0), p(0, 0, 1), p(0, 1, 1), p(1, 1, 1), p(1, 0, 1)),  # lid z = Lz
        ((1.0, 0.0, 0.0), p(0, 0, 0), p(0, 1, 0), p(0, 1, 1), p(0, 0, 1)),  # wall x = -Lx/2
        ((-1.0, 0.0, 0.0), p(1, 0, 0), p(1, 0, 1), p(1, 1, 1), p(1, 1, 0)),  # wall x = +Lx/2
        ((0.0, 1.0, 0.0), p(0, 0, 0), p(0, 0, 1), p(1, 0, 1), p(1, 0, 0)),  # wall y = -Ly/2
        ((0.0, -1.0, 0.0), p(0, 1, 0), p(1, 1, 0), p(1, 1, 1), p(0, 1, 1)),  # wall y = +Ly/2
    ]
    tris = []
    for n, a, b, c, d in quads:
        tris.append((n, a, b, c))
        tris.append((n, a, c, d))
    return tris


def box_stl(inner_size: tuple[float, float, float], name: str = "container") -> str:
    """ASCII STL text of the closed box (SI units, metres)."""
    lines = [f"solid {name}"]
    for n, *verts in box_faces(inner_size):
        lines.append(f"  facet normal {n[0]:g} {n[1]:g} {n[2]:g}")
        lines.append("    outer loop")
        for v in verts:
            lines.append(f"      vertex {v[0]:.17g} {v[1]:.17g} {v[2]:.17g}")
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append(f"endsolid {name}")
    return "\n".join(lines) + "\n"


def write_box_stl(path: Path, inner_size: tuple[float, float, float]) -> Path:
    path = Path(path)
    write_text(path, box_stl(inner_size))
    return path
