"""A run folder is the package's own (engines/rundir.py), tried as a careless user would:
`-o` on a folder of the user's, files under the package's output names, a scene inside
`post/`, a folder of an older version, two runs into one folder, a full disk, and a
refusal that must come before anything is cleared.

Every run here is the reference engine on 0.01 s of a drop (well under a second), or no
run at all: the refusals come before any engine starts.
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from conftest import SCENES

from damper_analysis import cli
from damper_analysis.engines.rundir import LOCK, MANIFEST, RunDirectory
from damper_analysis.model.scene import load_scene
from damper_analysis.studies.validation import validate

DROP = SCENES / "single_drop.yaml"
SHORT = ("--set", "numerics.duration=0.01", "-q")
DAMPER = str(Path(sys.executable).with_name("damper"))


def damper(capsys, *argv) -> tuple[int, str]:
    code = cli.main([str(a) for a in argv])
    return code, capsys.readouterr().err


def run(capsys, out: Path, *extra, scene: Path = DROP, engine: str = "reference") -> tuple[int, str]:
    return damper(capsys, "run", scene, "-e", engine, "-o", out, *SHORT, *extra)


def listing(folder: Path) -> dict[str, bytes]:
    """Every file below folder with its content."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def one_line_refusal(code: int, err: str, *fragments: str) -> None:
    assert code == 2 and err.startswith("damper: ") and err.count("\n") == 1, (code, err)
    for f in fragments:
        assert f in err, (f, err)


# -- the user's files ---------------------------------------------------------------------


def test_a_folder_of_the_users_is_refused_and_left_as_it_was(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("my notes")
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "rig.csv").write_text("t,x\n")
    before = listing(tmp_path)
    code, err = run(capsys, tmp_path)
    one_line_refusal(code, err, "notes.txt", "data/rig.csv", "damper did not write", "--force")
    assert listing(tmp_path) == before  # not even a lock or a manifest


def test_force_runs_beside_the_users_files_and_keeps_them(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("my notes")
    for _ in range(2):  # the second run clears the first's outputs, never the notes
        code, err = run(capsys, tmp_path, "--force")
        assert code == 0, err
        assert (tmp_path / "notes.txt").read_text() == "my notes" and (tmp_path / "trace.json").is_file()
    written = json.loads((tmp_path / MANIFEST).read_text())["written"]
    assert "notes.txt" not in written and {"trace.csv", "trace.json", "metrics.json", "run_scene.yaml"} <= set(written)
    code, err = run(capsys, tmp_path)  # still the user's file: refused without --force
    one_line_refusal(code, err, "notes.txt")


@pytest.mark.parametrize(
    "engine,name,command",
    [
        ("yade", "script.py", "render"),
        ("yade", "script.py", "run"),
        ("liggghts", "in.liggghts", "render"),
        ("liggghts", "particles.data", "run"),
        ("reference", "trace.csv", "run"),
        ("reference", "post/my_frames.vtp", "run"),
    ],
)
def test_a_users_file_under_an_output_name_is_never_overwritten(tmp_path, capsys, engine, name, command):
    (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
    (tmp_path / name).write_text("the user's own")
    before = listing(tmp_path)
    for force in ((), ("--force",)):  # not even with --force
        code, err = damper(capsys, command, DROP, "-e", engine, "-o", tmp_path, *force)
        one_line_refusal(code, err, name, "where the run writes")
        assert listing(tmp_path) == before


@pytest.mark.security
def test_a_scene_inside_post_is_never_cleared(tmp_path, capsys):
    # `post/` was removed wholesale by every run, even without --dump, the input with it
    (tmp_path / "post").mkdir()
    scene = tmp_path / "post" / "scene.yaml"
    shutil.copy(DROP, scene)
    before = listing(tmp_path)
    for force in ((), ("--force",)):
        code, err = run(capsys, tmp_path, *force, scene=scene)
        one_line_refusal(code, err, "holds the input scene", "post/scene.yaml")
        assert listing(tmp_path) == before


def test_a_rerun_clears_only_what_the_manifest_lists(tmp_path, capsys):
    code, err = run(capsys, tmp_path, "--dump")
    assert code == 0, err
    frames = sorted(p.name for p in (tmp_path / "post").iterdir())
    assert "damper.pvd" in frames and len(frames) > 3
    code, err = run(capsys, tmp_path)  # no --dump: the frames of the first run go
    assert code == 0, err
    assert not (tmp_path / "post").exists()
    # a file the user puts into post/ afterwards is theirs: refused, kept
    code, err = run(capsys, tmp_path, "--dump")
    (tmp_path / "post" / "annotated.png").write_bytes(b"\x89PNG")
    code, err = run(capsys, tmp_path, "--dump", "--force")
    one_line_refusal(code, err, "post/annotated.png")
    assert (tmp_path / "post" / "annotated.png").read_bytes() == b"\x89PNG"


def test_a_folder_of_an_older_version_counts_as_the_packages(tmp_path, capsys):
    # no manifest, but run_scene.yaml: the names the engines write are the package's
    for name in ("run_scene.yaml", "trace.csv", "yade.log", "script.py", "restart_forced_liggghts_123.data"):
        (tmp_path / name).write_text("old")
    (tmp_path / "post").mkdir()
    (tmp_path / "post" / "particles_00000.vtp").write_text("old")
    code, err = run(capsys, tmp_path)
    assert code == 0, err
    assert not any((tmp_path / n).exists() for n in ("yade.log", "script.py", "restart_forced_liggghts_123.data"))
    assert not (tmp_path / "post").exists() and (tmp_path / "trace.json").is_file()
    # ... but not a file of the user's in it
    other = tmp_path / "other"
    other.mkdir()
    (other / "run_scene.yaml").write_text("old")
    (other / "mine.txt").write_text("mine")
    code, err = run(capsys, other)
    one_line_refusal(code, err, "mine.txt")


# -- a check that refuses comes before anything is cleared ----------------------------------


@pytest.mark.parametrize("engine,e", [("liggghts", 0.02), ("yade", 0.1)])
def test_an_engines_restitution_limit_refuses_before_the_folder_is_touched(tmp_path, capsys, engine, e):
    # LIGGGHTS takes coefficientRestitution above 0.05, YADE's clipped law reaches 0.135:
    # refused by `check -e`, `render`, `run` and the pipeline's planning (validate), and a
    # finished run in the folder survives the refused one.
    code, err = run(capsys, tmp_path)
    assert code == 0, err
    before = listing(tmp_path)
    low = ("--set", f"contact.restitution={{particle_particle: {e}, particle_wall: {e}}}")
    code, err = damper(capsys, "check", DROP, "-e", engine, *low)
    one_line_refusal(code, err, "restitution")
    for command in ("render", "run"):
        code, err = damper(capsys, command, DROP, "-e", engine, "-o", tmp_path, *low)
        one_line_refusal(code, err, "restitution")
        assert listing(tmp_path) == before
    scene = load_scene(DROP, {"contact": {"restitution": {"particle_particle": e, "particle_wall": e}}})
    with pytest.raises(ValueError, match="restitution"):
        validate(scene, engine)


# -- one run at a time ----------------------------------------------------------------------


def test_a_folder_another_run_holds_is_refused(tmp_path, capsys):
    code, err = run(capsys, tmp_path)
    assert code == 0, err
    before = listing(tmp_path)
    fd = os.open(tmp_path / LOCK, os.O_RDWR)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # as a running damper holds it
        os.ftruncate(fd, 0)
        os.pwrite(fd, b"4242\n", 0)
        code, err = run(capsys, tmp_path)
        one_line_refusal(code, err, "another damper run is writing into it", "4242")
        assert listing(tmp_path) == {**before, LOCK: b"4242\n"}  # the finished run is intact
    finally:
        os.close(fd)
    code, err = run(capsys, tmp_path)  # the lock dies with its holder
    assert code == 0, err


def test_a_second_real_run_into_a_running_ones_folder_is_refused(tmp_path):
    # Two real `damper run` processes: the second is refused (exit 2) while the first holds
    # the folder, which it goes on with. The first would run 20 s of the drop (68 million
    # steps, about 40 s); it is stopped once the second has been refused.
    cmd = [DAMPER, "run", str(DROP), "-e", "reference", "-o", str(tmp_path / "run"), "-q"]
    # SIGINT as a terminal's: a test run in the background (`cmd &`) inherits it ignored,
    # and the in-process reference engine would then finish its 20 s
    first = subprocess.Popen(
        [*cmd, "--set", "numerics.duration=20"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        while not (tmp_path / "run" / "run_scene.yaml").exists():  # written under the lock
            assert first.poll() is None, first.communicate()[1]
            time.sleep(0.05)
        second = subprocess.run([*cmd, "--set", "numerics.duration=0.01"], capture_output=True, text=True)
        assert first.poll() is None, "the first run ended: the check proves nothing"
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate()
    assert second.returncode == 2, second.stderr
    assert "another damper run is writing into it" in second.stderr and str(first.pid) in second.stderr
    assert first.returncode == 130  # interrupted by the test, as asked


# -- a full disk ------------------------------------------------------------------------------


def full_disk_run(tmp_path: Path, size: str, engine: str = "reference") -> subprocess.CompletedProcess:
    """`damper run` into a tmpfs of `size`, mounted in a mount namespace of its own."""
    if shutil.which("unshare") is None:
        pytest.skip("no unshare here")
    mnt = tmp_path / "disk"
    mnt.mkdir()
    script = f'mount -t tmpfs -o size={size} none "$1" && shift && exec "$@"'
    cmd = ["unshare", "--mount", "--map-root-user", "sh", "-c", script, "sh", str(mnt), DAMPER, "run", str(DROP)]
    cmd += ["-e", engine, "-o", str(mnt / "run"), *SHORT]
    env = {**os.environ, "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}
    done = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if "mount" in done.stderr and "permission denied" in done.stderr.lower():
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.strip()}")
    return done


@pytest.mark.parametrize("size", ["12k", "20k"])
def test_a_full_disk_is_named_with_the_file(tmp_path, size):
    # 12k: the reference's log or the manifest does not fit; 20k: the trace table
    done = full_disk_run(tmp_path, size)
    assert done.returncode == 2, done.stderr
    assert done.stderr.startswith("damper: disk full: cannot write ") and done.stderr.count("\n") == 1, done.stderr
    assert str(tmp_path / "disk" / "run") in done.stderr  # the file, in the run folder
    assert "No space left on device" in done.stderr


@pytest.mark.engine
@pytest.mark.requires_engine("liggghts")
def test_an_engine_that_fills_the_disk_is_told_so(tmp_path):
    # LIGGGHTS writes its rows into a 60 kB disk until it is full: its output is cut short
    # (a numpy shape error before), named as a full disk, with the log, exit code 3
    done = full_disk_run(tmp_path, "60k", engine="liggghts")
    assert done.returncode == 3, done.stderr
    assert "damper: disk full: the file system holding" in done.stderr and "log: " in done.stderr, done.stderr
    assert not (tmp_path / "disk" / "run" / "trace.json").exists()


def test_the_manifest_declares_before_anything_is_written(tmp_path):
    folder = RunDirectory(tmp_path / "run", ("trace.csv", "trace.json", "post"))
    with folder.claimed():
        declared = json.loads((tmp_path / "run" / MANIFEST).read_text())["declared"]
        assert declared == ["post", "trace.csv", "trace.json"]
        (tmp_path / "run" / "trace.csv").write_text("x")
    assert yaml.safe_load((tmp_path / "run" / MANIFEST).read_text())["written"] == ["trace.csv"]
