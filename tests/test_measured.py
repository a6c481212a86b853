"""`damper metrics RUN --measured FILE` (results/measured.py): a rig trace read with its
stated units gets the same metrics as the run; an acceleration gives a closed-form
oscillator's damping; a file that cannot be read is refused naming the column."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
from conftest import SCENES, drawn_png

from damper_analysis import cli
from damper_analysis.engines import get_engine
from damper_analysis.model.scene import load_scene
from damper_analysis.results.measured import STANDARD_GRAVITY, read_measured
from damper_analysis.results.metrics import compute_metrics


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A finished reference run: the one-sphere impact damper, 0.3 s."""
    out = tmp_path_factory.mktemp("run")
    get_engine("reference").run(load_scene(SCENES / "one_particle_box.yaml", {"numerics.duration": 0.3}), out)
    return out


def damper(capsys, *argv) -> tuple[int, str, str]:
    code = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_the_runs_own_trace_in_mm_and_ms_gives_the_runs_metrics(run, tmp_path, capsys):
    t = pd.read_csv(run / "trace.csv")
    path = tmp_path / "rig.csv"
    pd.DataFrame({"t [ms]": 1e3 * t["t"], "x [mm]": 1e3 * t["box_x"]}).to_csv(path, index=False)
    png = tmp_path / "overlay.png"
    code, out, err = damper(capsys, "metrics", run, "--measured", path, "--plot", png, "--json")
    assert code == 0 and drawn_png(png) and "plot:" in err
    data = json.loads(out)
    assert data["measured"]["quantity"] == "displacement"
    # equal but for the mm/ms round trip's last bits (amplified in the fit's extrapolation)
    for key in ("period", "fit_decay_time", "initial_amplitude"):
        assert data["measured"][key] == pytest.approx(data["run"][key], rel=1e-6), key
    assert data["measured"]["damping_ratio"] == pytest.approx(data["run"]["damping_ratio"], rel=1e-6)


def test_an_acceleration_in_g_gives_the_oscillators_damping(tmp_path):
    # x = A exp(-zeta w t) cos(w_d t): delta = 2 pi zeta / sqrt(1 - zeta^2) per cycle
    A, f, zeta = 2e-3, 12.0, 0.02
    w = 2 * math.pi * f
    wd = w * math.sqrt(1 - zeta**2)
    t = np.arange(0, 2.0, 1e-4)
    x = A * np.exp(-zeta * w * t) * np.cos(wd * t)
    a = np.gradient(np.gradient(x, t, edge_order=2), t, edge_order=2)
    path = tmp_path / "accelerometer.csv"
    pd.DataFrame({"t [s]": t, "a [g]": a / STANDARD_GRAVITY}).to_csv(path, index=False)
    m = read_measured(path)
    assert m.quantity == "acceleration"
    metrics = compute_metrics(m.trace())
    assert np.median(metrics["log_decrement"]) == pytest.approx(2 * math.pi * zeta / math.sqrt(1 - zeta**2), rel=0.01)
    assert np.median(metrics["damping_ratio"]) == pytest.approx(zeta, rel=0.01)
    # the displacement -a / w^2: the first amplitude is the mean of the release peak A and the
    # next half cycle's A exp(-zeta w pi / w_d), to the (zeta)^2 of w_d versus w
    assert metrics["amplitude"][0] == pytest.approx(A * (1 + math.exp(-zeta * w * math.pi / wd)) / 2, rel=0.01)


@pytest.mark.parametrize(
    "header, rows, words",
    [
        ("t,x", "0,1", ["'t'", "name [unit]"]),
        ("t [s],x [inch]", "0,1", ["'x [inch]'", "'inch'", "mm"]),
        ("t [s],x [m],a [g]", "0,1,1", ["exactly one of x"]),
        ("t [s],x [m]", "0,abc", ["'x [m]'", "row 1", "'abc'"]),
    ],
)
def test_a_file_that_cannot_be_used_is_refused_naming_the_column(run, tmp_path, capsys, header, rows, words):
    path = tmp_path / "bad.csv"
    path.write_text(header + "\n" + "\n".join([rows] * 20) + "\n")
    code, out, err = damper(capsys, "metrics", run, "--measured", path)
    assert code == 2 and out == "" and err.startswith("damper: ") and err.count("\n") == 1, err
    assert all(w in err for w in words), err
