"""A batch: the seeds of a case run in one process (`damper run --seeds`, runner.run_batch)
write, per seed, the run folder that a single `damper run --set particles.seed=S` writes:
the same files, the same trace to the bit, the same metrics but for the timings."""

from __future__ import annotations

import json

import pytest
from conftest import SCENES

from damper_analysis.cli import main
from damper_analysis.model.scene import SceneError
from damper_analysis.runner import seed_runs

BASELINE = str(SCENES / "baseline.yaml")
SMALL = [
    *("--set", "particles.count=12"),
    *("--set", "numerics.duration=0.05"),
    *("--set", "numerics.settling_time=0.02"),
    *("--set", "numerics.output_interval=0.004"),  # 25 rows a period of the 10 Hz box: 20 resolve it
]
TIMINGS = {"wall_seconds", "us_per_step", "run_seconds", "run_cpu_seconds", "compile_seconds"}


def without_timings(value):
    """A JSON document with every timing (which no two runs share) left out."""
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if k not in TIMINGS}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def files(folder):
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file())


def test_batch_writes_per_seed_the_folder_of_a_single_run(tmp_path, capsys):
    assert main(["run", BASELINE, "-e", "reference", "-q", "-o", str(tmp_path / "batch" / "seed{seed}"),
                 "--seeds", "1", "2", *SMALL]) == 0  # fmt: skip
    for seed in (1, 2):
        assert main(["run", BASELINE, "-e", "reference", "-q", "-o", str(tmp_path / f"single{seed}"),
                     "--set", f"particles.seed={seed}", *SMALL]) == 0  # fmt: skip
    capsys.readouterr()
    traces = {}
    for seed in (1, 2):
        batch, single = tmp_path / "batch" / f"seed{seed}", tmp_path / f"single{seed}"
        assert files(batch) == files(single) and "trace.csv" in files(batch)
        traces[seed] = (batch / "trace.csv").read_bytes()
        assert traces[seed] == (single / "trace.csv").read_bytes()  # bit-identical
        assert (batch / "run_scene.yaml").read_text() == (single / "run_scene.yaml").read_text()
        for name in ("trace.json", "metrics.json"):
            a, b = (json.loads((f / name).read_text()) for f in (batch, single))
            assert without_timings(a) == without_timings(b), name
    assert traces[1] != traces[2]  # the seed placed the packing


def test_batch_json_names_each_seed(tmp_path, capsys):
    assert main(["run", BASELINE, "-e", "reference", "-q", "--json", "-o", str(tmp_path / "s{seed}"),
                 "--seeds", "3", *SMALL]) == 0  # fmt: skip
    out = json.loads(capsys.readouterr().out)
    assert list(out) == ["3"] and out["3"]["engine"] == "reference"


@pytest.mark.parametrize(
    "output,extra,fragment",
    [
        ("run", ["--seeds", "1", "2"], "must hold {seed} with several --seeds"),
        ("s{seed}", ["--seeds", "1", "2", "--set", "particles.seed=4"], "particles.seed=4 is set and seeds [1, 2]"),
        ("s{seed}", ["--seeds", "1", "1"], "a seed is given twice"),
    ],
)
def test_batch_refuses_bad_seeds_before_any_run(tmp_path, capsys, output, extra, fragment):
    assert main(["run", BASELINE, "-e", "reference", "-q", "-o", str(tmp_path / output), *extra, *SMALL]) == 2
    assert fragment in capsys.readouterr().err
    assert not any(tmp_path.iterdir())  # nothing written


def test_seed_runs_fill_the_pattern_and_set_the_seed(tmp_path):
    runs = seed_runs(BASELINE, [5, 7], tmp_path / "r{seed}", {"particles.count": 12})
    assert [r.outdir for r in runs] == [tmp_path / "r5", tmp_path / "r7"]
    assert [r.scene.particles.seed for r in runs] == [5, 7]
    with pytest.raises(SceneError, match="must hold"):
        seed_runs(BASELINE, [5, 7], tmp_path / "r")
