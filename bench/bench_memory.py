"""The memory estimate of studies/resources.py against what the engines take, side by side.

    .venv/bin/python bench/bench_memory.py                 # cubes of 0.05, 0.3, 0.4 m
    .venv/bin/python bench/bench_memory.py --sides 0.05 0.6

One 4 mm sphere in cubes of growing side: what grows is the neighbour grid (the
reference's linked cells of 4.4 mm over the box, LIGGGHTS' bins of 2.4 mm over its domain).
Printed per side: the reference's allocation as estimated (reference_allocation_mb) and as
tracemalloc counts it during a real run, LIGGGHTS' bins as estimated (grid_mb) and its peak
resident memory (VmHWM, read while it runs) less the smallest cube's, with the ratio of
each estimate to its measurement, and the bytes per LIGGGHTS bin (LIGGGHTS_BIN_BYTES).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import tempfile
import time
import tracemalloc
from pathlib import Path

from damper_analysis.engines import get_engine
from damper_analysis.engines.liggghts.adapter import LiggghtsEngine, liggghts_environment
from damper_analysis.model.scene import load_scene
from damper_analysis.studies.resources import grid_mb, neighbour_cells, reference_allocation_mb

DROP = Path(__file__).resolve().parents[1] / "config" / "scenes" / "single_drop.yaml"


def cube(side: float, steps: int) -> object:
    duration = steps * 2.966e-7  # the drop's step
    return load_scene(
        DROP,
        {
            "container": {"inner_size": [side, side, side]},
            "particles": {"positions": [[0.0, 0.0, 0.01]]},
            "numerics": {"duration": duration, "output_interval": duration / 2},
        },
    )


def traced_mb(scene, work: Path) -> float:
    engine = get_engine("reference")
    engine.run(scene, work / "warm")
    tracemalloc.start()
    engine.run(scene, work / "run")
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 2**20


def liggghts_hwm_mb(scene, work: Path) -> float:
    LiggghtsEngine().render(scene, work)
    cmd = ["liggghts", "-in", "in.liggghts", "-log", "none", "-echo", "none", "-nocite"]
    proc = subprocess.Popen(cmd, cwd=work, stdout=subprocess.DEVNULL, env=liggghts_environment())
    peak = 0
    while proc.poll() is None:
        try:
            status = Path(f"/proc/{proc.pid}/status").read_text()
        except OSError:
            break
        if "VmHWM:" in status:
            peak = max(peak, int(status.split("VmHWM:")[1].split()[0]))
        time.sleep(0.01)
    proc.wait()
    return peak / 1024


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sides", type=float, nargs="+", default=[0.05, 0.3, 0.4])
    ap.add_argument("--no-liggghts", action="store_true")
    args = ap.parse_args()
    work = Path(tempfile.mkdtemp(prefix="bench_memory_"))
    try:
        print(f"{'side m':>7} {'ref cells':>10} {'ref est MB':>10} {'traced MB':>10} {'ratio':>6}", end="")
        print("" if args.no_liggghts else f" {'lig bins':>10} {'bins MB':>8} {'RSS+ MB':>8} {'ratio':>6} {'B/bin':>6}")
        base_rss = base_bins = None
        for side in sorted(args.sides):
            scene = cube(side, 67)
            est, traced = reference_allocation_mb(scene), traced_mb(scene, work / f"ref{side}")
            line = f"{side:7.3f} {neighbour_cells(scene, 'reference'):10.3g} {est:10.2f} {traced:10.2f} {est / traced:6.2f}"
            if not args.no_liggghts:
                lscene = cube(side, 1000)
                rss, bins = liggghts_hwm_mb(lscene, work / f"lig{side}"), neighbour_cells(lscene, "liggghts")
                if base_rss is None:
                    base_rss, base_bins, base_mb = rss, bins, grid_mb(lscene, "liggghts")
                    line += f" {bins:10.3g} {'':>8} {'(base)':>8}"
                else:
                    grown, est_mb = rss - base_rss, grid_mb(lscene, "liggghts") - base_mb
                    per_bin = grown * 2**20 / (bins - base_bins)
                    line += f" {bins:10.3g} {est_mb:8.1f} {grown:8.1f} {est_mb / grown:6.2f} {per_bin:6.1f}"
            print(line)
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
