"""ParaView files of a run (the run option `dump`, every engine): `post/particles_NNNNN.vtp`
(VTK XML PolyData: one point per sphere with the arrays radius, velocity and spin, m,
m/s, rad/s), `post/box_NNNNN.vtp` (the box's inner region at its displacement X, six
quads) and `post/damper.pvd`, the collection that gives every frame its physical time
from the release (part 0 the particles, part 1 the box). Open `damper.pvd` in ParaView;
a Glyph filter (sphere, scale by `radius`, factor 2) shows the spheres.

Each engine hands over its frames in the same form (`Frame`); this module alone writes
them, so the files are alike whatever ran.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from damper_analysis.model.files import write_text

POST = "post"
COLLECTION = "damper.pvd"


@dataclass(frozen=True)
class Frame:
    """The fill at one time: t since the release (s), centres, radii, velocities and spins
    (n x 3, n, n x 3, n x 3, SI), and the box displacement X (m)."""

    t: float
    pos: np.ndarray
    radius: np.ndarray
    vel: np.ndarray
    omega: np.ndarray
    box_x: float


def _array(name: str, values: np.ndarray, components: int) -> str:
    flat = " ".join(f"{v:.9g}" for v in np.asarray(values, dtype=float).ravel())
    return (
        f'<DataArray type="Float64" Name="{name}" NumberOfComponents="{components}" format="ascii">{flat}</DataArray>'
    )


def _particles_vtp(f: Frame) -> str:
    n = len(f.radius)
    conn = " ".join(str(i) for i in range(n))
    offs = " ".join(str(i + 1) for i in range(n))
    return (
        '<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">\n<PolyData>\n'
        f'<Piece NumberOfPoints="{n}" NumberOfVerts="{n}" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="0">\n'
        f"<Points>{_array('position', f.pos, 3)}</Points>\n"
        f'<PointData Scalars="radius" Vectors="velocity">{_array("radius", f.radius, 1)}'
        f"{_array('velocity', f.vel, 3)}{_array('spin', f.omega, 3)}</PointData>\n"
        f'<Verts><DataArray type="Int64" Name="connectivity" format="ascii">{conn}</DataArray>'
        f'<DataArray type="Int64" Name="offsets" format="ascii">{offs}</DataArray></Verts>\n'
        "</Piece>\n</PolyData>\n</VTKFile>\n"
    )


# the inner region's corners (unit box, x in [-1/2, 1/2], y in [-1/2, 1/2], z in [0, 1]) and faces
_CORNERS = np.array([(x, y, z) for z in (0, 1) for y in (-0.5, 0.5) for x in (-0.5, 0.5)])
_FACES = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]


def _box_vtp(box_x: float, size: Sequence[float]) -> str:
    pts = _CORNERS * np.asarray(size) + np.array([box_x, 0.0, 0.0])
    conn = " ".join(str(i) for face in _FACES for i in face)
    offs = " ".join(str(4 * (k + 1)) for k in range(len(_FACES)))
    return (
        '<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">\n<PolyData>\n'
        '<Piece NumberOfPoints="8" NumberOfVerts="0" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="6">\n'
        f"<Points>{_array('position', pts, 3)}</Points>\n"
        f'<Polys><DataArray type="Int64" Name="connectivity" format="ascii">{conn}</DataArray>'
        f'<DataArray type="Int64" Name="offsets" format="ascii">{offs}</DataArray></Polys>\n'
        "</Piece>\n</PolyData>\n</VTKFile>\n"
    )


def write_paraview(outdir: Path, frames: list[Frame], box_size: Sequence[float]) -> Path:
    """Write the frames into outdir/post (cleared of a previous run's files first); returns
    the path of the collection damper.pvd."""
    post = Path(outdir) / POST
    post.mkdir(parents=True, exist_ok=True)
    for old in [*post.glob("*.vtp"), *post.glob("*.pvd")]:
        old.unlink()
    entries = []
    for k, f in enumerate(frames):
        for part, (stem, text) in enumerate((("particles", _particles_vtp(f)), ("box", _box_vtp(f.box_x, box_size)))):
            name = f"{stem}_{k:05d}.vtp"
            write_text(post / name, text)
            entries.append(f'<DataSet timestep="{f.t:.12g}" group="" part="{part}" file="{name}"/>')
    pvd = post / COLLECTION
    write_text(
        pvd,
        '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n<Collection>\n'
        + "\n".join(entries)
        + "\n</Collection>\n</VTKFile>\n",
    )
    return pvd


def frames_every(times: np.ndarray, interval: float | None) -> np.ndarray:
    """Indices of the rows to dump: the first, then the row nearest each further multiple
    of `interval` s from the first (within half a row; every row when interval is None or
    not longer than the row spacing)."""
    if interval is None or len(times) < 2:
        return np.arange(len(times))
    half = 0.5 * float(np.median(np.diff(times)))
    picks, due = [], times[0]
    for i, t in enumerate(times):
        if t >= due - half:
            picks.append(i)
            due = times[0] + interval * (np.floor((t + half - times[0]) / interval) + 1)
    return np.array(picks, dtype=int)


# --- reading back (tests, and a quick look without ParaView) -----------------------------------


def read_collection(pvd: Path) -> list[tuple[float, int, Path]]:
    """(time, part, file) of every dataset of a .pvd."""
    root = ET.parse(pvd).getroot()
    return [
        (float(d.get("timestep", "nan")), int(d.get("part", "0")), Path(pvd).parent / d.get("file", ""))
        for d in root.iter("DataSet")
    ]


def read_points(vtp: Path) -> dict[str, np.ndarray]:
    """The points and point arrays of a .vtp this module wrote: {'position': n x 3, name: ...}."""
    piece = ET.parse(vtp).getroot().find("PolyData/Piece")
    if piece is None:
        raise ValueError(f"{vtp}: no PolyData piece")
    out: dict[str, np.ndarray] = {}
    for arr in piece.iter("DataArray"):
        name = arr.get("Name", "")
        if name in ("connectivity", "offsets"):
            continue
        k = int(arr.get("NumberOfComponents", 1))
        values = np.array((arr.text or "").split(), dtype=float)
        out[name] = values.reshape(-1, k) if k > 1 else values
    return out
