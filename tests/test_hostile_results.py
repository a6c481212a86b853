"""Results the run cannot resolve, and results changed after the run, tried as a careless
or hostile user would:

- a drive (or the free box's own motion) faster than the output rows or the steps
  resolve is refused before any engine starts (it gave exit 0 and a fill mass of -64
  times the real one);
- a trace edited after the run is refused by `metrics` and `compare` (the sidecar's
  sha256 of the table), and metrics read from another table are stale;
- `compare` of runs read at different thresholds is refused (it printed +107 % for a
  trace against itself);
- a measured trace on a 1e-300 s time scale, a plot of an unknown format, a read-only
  install run without a writable HOME (numba's cache) are refusals or work, never an
  internal error.
"""

from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT, SCENES
from test_hostile import damper, refused  # one line on stderr, the exit code, nothing on stdout

import reference_solver
from damper_analysis import cli

DROP = SCENES / "single_drop.yaml"
BASELINE = SCENES / "baseline.yaml"
DAMPER = str(Path(sys.executable).with_name("damper"))


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    """A finished reference run of 0.01 s of the drop (well under a second)."""
    run = tmp_path_factory.mktemp("runs") / "drop"
    assert cli.main(["run", str(DROP), "-e", "reference", "-o", str(run), "-q", "--set", "numerics.duration=0.01"]) == 0
    return run


# -- what the rows and steps cannot resolve -----------------------------------------------------

# the baseline's box prescribed to move: no spring, mass, damper or initial displacement
HARMONIC = ["container.mass=null", "container.stiffness=null", "container.damper=null", "effects.damper=false",
            "container.excitation.initial_displacement=null"]  # fmt: skip


@pytest.mark.parametrize(
    "changes,fragment",
    [
        # 100 Hz at the baseline's 1 ms rows: 10 rows a period
        ([*HARMONIC, "container.excitation={kind: harmonic, amplitude: 0.0001, frequency: 100.0}"],
         "gives 10 rows a period, at least 20"),
        (["container.excitation={kind: force, amplitude: 0.5, frequency: 100.0}"], "gives 10 rows a period"),
        # a stiff spring: the free box at 503 Hz, read from 2 rows a period
        (["container.stiffness=1.0e+6"], "the box's natural frequency"),
        # the steps: a 1 ms step (unstable is allowed, so only the resolution refuses it)
        ([*HARMONIC, "container.excitation={kind: harmonic, amplitude: 0.0001, frequency: 25.0}",
          "numerics.timestep=0.001", "numerics.timestep_fraction=null",
          "numerics.allow_unstable_timestep=true", "numerics.output_interval=0.001"], "steps a period, at least 100"),
    ],
)  # fmt: skip
def test_a_motion_the_run_cannot_resolve_is_refused(changes, fragment, capsys, tmp_path):
    sets = [a for c in changes for a in ("--set", c)]
    refused(capsys, 2, "check", BASELINE, *sets, fragments=[fragment])
    refused(capsys, 2, "run", BASELINE, "-e", "reference", "-o", tmp_path / "run", *sets, fragments=[fragment])
    assert not (tmp_path / "run").exists()


def test_the_shipped_forced_and_free_scenes_are_resolved(capsys):
    for scene in ("baseline", "driven_box", "one_particle_box"):
        assert cli.main(["check", str(SCENES / f"{scene}.yaml")]) == 0, capsys.readouterr().err


# -- a trace changed after the run -----------------------------------------------------------------


def edit_one_cell(run: Path) -> None:
    lines = (run / "trace.csv").read_text().splitlines(keepends=True)
    head, *cells = lines[5].split(",")
    lines[5] = ",".join([head, *cells[:-1], f"{float(cells[-1]) + 1e-9!r}\n"])  # same columns and rows
    (run / "trace.csv").write_text("".join(lines))


def test_a_trace_edited_after_the_run_is_refused(finished, tmp_path, capsys):
    run = tmp_path / "edited"
    shutil.copytree(finished, run)
    sidecar = json.loads((run / "trace.json").read_text())
    assert len(sidecar["table_sha256"]) == 64
    edit_one_cell(run)
    for argv in (["metrics", run], ["compare", finished, run]):
        refused(capsys, 4, *argv, fragments=["trace.csv: its content is not what the run wrote"])


def test_metrics_of_another_table_are_stale(finished, tmp_path, capsys):
    # the table and its sidecar replaced by another run's, metrics.json left: stale
    other = tmp_path / "other"
    assert (
        cli.main(["run", str(DROP), "-e", "reference", "-o", str(other), "-q", "--set", "numerics.duration=0.012"]) == 0
    )
    capsys.readouterr()
    run = tmp_path / "mixed"
    shutil.copytree(finished, run)
    for name in ("trace.csv", "trace.json", "run_scene.yaml"):
        shutil.copy(other / name, run / name)
    refused(capsys, 4, "compare", finished, run, fragments=["metrics.json", "stale metrics"])


def test_compare_of_runs_read_at_different_thresholds_is_refused(finished, tmp_path, capsys):
    run = tmp_path / "again"
    shutil.copytree(finished, run)
    assert cli.main(["metrics", str(run), "--threshold", "0.2", "--json"]) == 0
    capsys.readouterr()
    refused(capsys, 2, "compare", finished, run, fragments=["different threshold", "0.05", "0.2", "--threshold 0.05"])
    assert cli.main(["metrics", str(run), "--threshold", "0.05", "--json"]) == 0  # read alike: compared
    capsys.readouterr()
    code, out, err = damper(capsys, "compare", finished, run)
    assert code == 0 and out.count("reference") == 2, err


# -- the remaining internal errors --------------------------------------------------------------------


def test_a_measured_trace_on_a_1e_300_s_time_scale_is_refused(finished, tmp_path, capsys):
    rows = "\n".join(f"{k * 1e-300:.6g},{5.0 * (-0.9) ** k:.6g}" for k in range(64))
    (tmp_path / "m.csv").write_text(f"t [s],x [mm]\n{rows}\n")
    refused(capsys, 2, "metrics", finished, "--measured", tmp_path / "m.csv", fragments=["t advances 1e-300 s a row"])


@pytest.mark.parametrize("name,fragment", [("out.xyz", ".xyz is not a format"), ("out", "no suffix")])
def test_a_plot_of_an_unknown_format_is_refused_before_any_work(finished, tmp_path, capsys, name, fragment):
    (tmp_path / "m.csv").write_text("t [s],x [mm]\n" + "\n".join(f"{k * 1e-3},{(-0.9) ** k}" for k in range(64)) + "\n")
    refused(capsys, 2, "metrics", finished, "--measured", tmp_path / "m.csv", "--plot", tmp_path / name,
            fragments=[fragment, ".png"])  # fmt: skip


def test_numba_uses_a_private_folder_of_the_temp_dir_without_a_writable_cache(monkeypatch, tmp_path):
    # neither beside the sources nor in the user's cache: a folder of the temp dir, this
    # user's own; one someone else made (here: open to all) is not used
    import numba

    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr(numba.config, "CACHE_DIR", numba.config.CACHE_DIR)  # restored after the test
    monkeypatch.setattr(reference_solver, "_writable", lambda folder: False)
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    reference_solver._numba_cache()
    ours = Path(os.environ["NUMBA_CACHE_DIR"])
    assert ours == tmp_path / f"numba-cache-{os.getuid()}" and stat.S_IMODE(ours.stat().st_mode) == 0o700
    ours.chmod(0o777)
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    reference_solver._numba_cache()
    assert Path(os.environ["NUMBA_CACHE_DIR"]) != ours and numba.config.CACHE_DIR == os.environ["NUMBA_CACHE_DIR"]


@pytest.mark.security
def test_a_read_only_install_without_a_writable_home_runs(tmp_path):
    # reference_solver/ and HOME read-only (bind mounts in a mount namespace of its own):
    # numba could cache nowhere and refused at import (an internal error); now it works
    if shutil.which("unshare") is None:
        pytest.skip("no unshare here")
    home = tmp_path / "home"
    home.mkdir()
    solver = ROOT / "reference_solver"
    script = (
        'set -e; for d in "$1" "$2"; do mount --bind "$d" "$d"; mount -o remount,bind,ro "$d" "$d"; done; '
        'shift 2; exec env -u XDG_CACHE_HOME -u NUMBA_CACHE_DIR HOME="$HOME_RO" "$@"'
    )
    cmd = ["unshare", "--mount", "--map-root-user", "sh", "-c", script, "sh", str(solver), str(home)]
    cmd += [DAMPER, "check", str(DROP), "-e", "reference"]  # numba refused at import: check is enough
    done = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "HOME_RO": str(home)})
    if done.returncode != 0 and "mount" in done.stderr and "ermission" in done.stderr:
        pytest.skip(f"cannot bind-mount here: {done.stderr.strip()}")
    assert done.returncode == 0 and "valid" in done.stdout, done.stderr
