"""The memory estimate (studies/resources.py) against real allocations: the reference's
arrays as tracemalloc counts them, LIGGGHTS' neighbour bins as the resident memory of a
real run. Both grow with the box for a given sphere (the neighbour grid), which the
estimate ignored before: 70 spheres in a 5 m box asked for 33 GB while `check` said 680 MB.
"""

from __future__ import annotations

import subprocess
import time
import tracemalloc
from pathlib import Path

import pytest
from conftest import SCENES

from damper_analysis import cli
from damper_analysis.engines import get_engine
from damper_analysis.model.scene import load_scene
from damper_analysis.studies.resources import grid_mb, neighbour_cells, reference_allocation_mb

DROP = SCENES / "single_drop.yaml"


def drop_in_a_cube(side: float, steps: int = 67) -> object:
    """One sphere in a cube; a few steps: the allocation is the point, not the motion."""
    duration = steps * 2.966e-7
    over = {"container": {"inner_size": [side, side, side]}, "particles": {"positions": [[0.0, 0.0, 0.01]]}}
    over["numerics"] = {"duration": duration, "output_interval": duration / 2}
    return load_scene(DROP, over)


def traced_peak_mb(scene, tmp_path) -> float:
    engine = get_engine("reference")
    engine.run(scene, tmp_path / "warm")  # numba's compile and the imports, outside the count
    tracemalloc.start()
    try:
        engine.run(scene, tmp_path / "run")
        return tracemalloc.get_traced_memory()[1] / 2**20
    finally:
        tracemalloc.stop()


def test_the_reference_allocation_is_counted(tmp_path):
    # one sphere in a 0.6 m cube: 136^3 = 2.5e6 cells of 4.4 mm, 38 MB of grid; the rest of
    # the run (trace, sidecar) is < 1 MB. Measured: estimate 38.1 MB, traced peak 38.9 MB.
    scene = drop_in_a_cube(0.6)
    assert neighbour_cells(scene, "reference") == 136**3
    estimate, peak = reference_allocation_mb(scene), traced_peak_mb(scene, tmp_path)
    assert estimate == pytest.approx(peak, rel=0.15), (estimate, peak)


def test_the_reference_pair_list_is_counted(tmp_path):
    # 400 spheres of 1 to 4 mm: room for 92 partners a sphere in the Verlet list, 37,000
    # slots of 250 bytes (friction on): 8.8 MB against a grid of a few kB.
    scene = load_scene(
        SCENES / "baseline.yaml",
        {
            "container": {"inner_size": [0.06, 0.04, 0.04]},
            "particles": {"diameter": None, "size_distribution": {"min": 0.001, "max": 0.004}, "count": 400},
            "numerics": {"duration": 2e-5, "settling_time": 1e-5, "output_interval": 1e-5},
        },
    )
    estimate, peak = reference_allocation_mb(scene), traced_peak_mb(scene, tmp_path)
    assert estimate > 5
    assert estimate == pytest.approx(peak, rel=0.25), (estimate, peak)


def liggghts_rss_mb(scene, tmp_path) -> float:
    """Peak resident memory of LIGGGHTS running the scene's deck, MB: its VmHWM, read while
    it runs (its rusage would count the Python image it was forked from)."""
    from damper_analysis.engines.liggghts.adapter import LiggghtsEngine, liggghts_environment

    LiggghtsEngine().render(scene, tmp_path)
    proc = subprocess.Popen(
        ["liggghts", "-in", "in.liggghts", "-log", "none", "-echo", "none", "-nocite"],
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=liggghts_environment(),
    )
    peak_kb = 0
    while proc.poll() is None:
        try:
            status = Path(f"/proc/{proc.pid}/status").read_text()
        except OSError:
            break
        if "VmHWM:" in status:  # not once it is a zombie
            peak_kb = max(peak_kb, int(status.split("VmHWM:")[1].split()[0]))
        time.sleep(0.01)
    assert proc.wait() == 0
    return peak_kb / 1024


@pytest.mark.engine
@pytest.mark.requires_engine("liggghts")
def test_liggghts_bins_are_counted(tmp_path):
    # One sphere in a 0.35 m and a 0.05 m cube: the bins (half of d + skin = 2.4 mm) make
    # the difference of the two runs' peak RSS. Measured: 3.3e6 bins, 33 MB estimated, 31 MB
    # resident (9.3-9.9 bytes a bin at 0.3 and 0.4 m, bench/bench_memory.py).
    big, small = drop_in_a_cube(0.35, 1000), drop_in_a_cube(0.05, 1000)  # time for the watcher
    grown = liggghts_rss_mb(big, tmp_path / "big") - liggghts_rss_mb(small, tmp_path / "small")
    estimate = grid_mb(big, "liggghts") - grid_mb(small, "liggghts")
    assert estimate == pytest.approx(grown, rel=0.3), (estimate, grown)


# the baseline's 70 spheres in a 5 m box (it tried 12.6 GiB); 1 um spheres in the baseline's
# box, a short run (it asked for 219 TiB): 3.9e5 GB estimated on the reference
HUGE_GRIDS = {
    "box_5m": ["container.inner_size=[5, 5, 5]"],
    "sphere_1um": ["particles.diameter=1.0e-6", "numerics.duration=0.01", "numerics.settling_time=0.001"],
}


@pytest.mark.security
@pytest.mark.parametrize("grid", HUGE_GRIDS)
@pytest.mark.parametrize("engine,gb", [("reference", 30), ("liggghts", 100)])
def test_a_huge_box_for_its_spheres_is_refused_before_anything_is_allocated(engine, gb, grid, tmp_path, capsys):
    sets = [a for s in HUGE_GRIDS[grid] for a in ("--set", s)]
    for argv in (["check", SCENES / "baseline.yaml", "-e", engine],
                 ["run", SCENES / "baseline.yaml", "-e", engine, "-o", tmp_path / "run"]):  # fmt: skip
        code = cli.main([str(a) for a in [*argv, *sets]])
        err = capsys.readouterr().err
        assert code == 2 and "neighbour-grid cells" in err and "GB of memory" in err, err
        assert float(err.split("needs about ")[1].split(" GB")[0]) > gb
    assert not (tmp_path / "run").exists()
