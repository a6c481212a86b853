"""No engine run listens on a port (security): the real engines' process trees are watched
for listening sockets while they run.

YADE's launcher, run as the main program, starts a TCP Python prompt (ports 9000+) and an
XML-RPC server (21000+) on every interface; the adapter runs it as a module
(engines/yade/headless.py), which starts neither. OpenMPI listens too: a single LIGGGHTS
process starts a daemon (`orted`, a port on every interface) and its TCP transport
(1024+), `mpirun` its out-of-band channel on every interface; the adapter gives a single
rank no daemon and no TCP transport (liggghts/adapter.py QUIET_MPI) and runs `mpirun` in a
network namespace of its own (engines/private_network.py). Each case has its positive
control, the plain command under the same watcher, which must see the listeners: the
watcher can see what it is looking for.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import psutil
import pytest
from conftest import SCENES

from damper_analysis.engines import private_network

DAMPER = str(Path(sys.executable).with_name("damper"))
POLL = 0.05  # s between looks


def listening(root: psutil.Process) -> set[tuple[str, str, int]]:
    """(process name, address, port) of every listening socket of root and its descendants:
    TCP in LISTEN, UDP bound without a peer."""
    try:
        procs = [root, *root.children(recursive=True)]
    except psutil.NoSuchProcess:
        return set()
    found = set()
    for proc in procs:
        try:
            name, conns = proc.name(), proc.net_connections(kind="inet")
        except (psutil.NoSuchProcess, psutil.AccessDenied, psutil.ZombieProcess):
            continue
        for c in conns:
            bound_udp = c.type == socket.SOCK_DGRAM and c.laddr and not c.raddr
            if c.status == psutil.CONN_LISTEN or bound_udp:
                found.add((name, c.laddr.ip, c.laddr.port))
    return found


def network_namespaces(root: psutil.Process) -> set[tuple[str, str, str]]:
    """(process name, its parent's name, its network namespace) for root's descendants."""
    out = set()
    try:
        procs = root.children(recursive=True)
    except psutil.NoSuchProcess:
        return out
    for proc in procs:
        try:
            out.add((proc.name(), proc.parent().name(), os.readlink(f"/proc/{proc.pid}/ns/net")))
        except (OSError, AttributeError, psutil.NoSuchProcess, psutil.ZombieProcess):
            continue
    return out


def watch(
    cmd: list[str], cwd: Path, ready: Callable[[], bool], env: dict | None = None
) -> tuple[int, set, int, set[tuple[str, str, str]]]:
    """Run cmd, looking at its process tree every POLL s until it ends: (exit code, the
    listening sockets seen, the looks taken once `ready()` held, each process's network
    namespace)."""
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    root, seen, after_ready, spaces = psutil.Process(proc.pid), set(), 0, set()
    try:
        while proc.poll() is None:
            seen |= listening(root)
            spaces |= network_namespaces(root)
            if ready():
                after_ready += 1
            time.sleep(POLL)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait()
    return proc.returncode, seen, after_ready, spaces


def logged(log: Path, text: str) -> Callable[[], bool]:
    return lambda: log.is_file() and text in log.read_text(errors="replace")


@pytest.mark.security
@pytest.mark.engine
@pytest.mark.requires_engine("yade")
def test_plain_yade_launcher_listens_the_control(tmp_path):
    # The control: the launcher as the main program, a script that sleeps 2 s.
    (tmp_path / "sleep.py").write_text("import time\nprint('SCRIPT STARTED', flush=True)\ntime.sleep(2)\n")
    log = tmp_path / "out.log"
    cmd = ["sh", "-c", f"exec yade -n -x sleep.py > {log} 2>&1"]
    code, seen, looks, _ = watch(cmd, tmp_path, logged(log, "SCRIPT STARTED"))
    assert code == 0 and looks >= 5
    ports = {port for _, _, port in seen}
    assert any(9000 <= p < 21000 for p in ports), seen  # the TCP Python prompt
    assert any(p >= 21000 for p in ports), seen  # the XML-RPC info server


@pytest.mark.security
@pytest.mark.engine
@pytest.mark.requires_engine("yade")
def test_yade_run_listens_on_no_port(tmp_path):
    run = tmp_path / "run"
    log = run / "yade.log"
    # 0.01 s of a drop: ~34,000 steps, a second or more of YADE stepping after the point
    # where its launcher would have started its servers ("Running script").
    cmd = [DAMPER, "run", str(SCENES / "single_drop.yaml"), "-e", "yade", "-o", str(run), "-q"]
    code, seen, looks, _ = watch([*cmd, "--set", "numerics.duration=0.01"], tmp_path, logged(log, "Running script"))
    assert code == 0, log.read_text() if log.is_file() else "no log"
    assert looks >= 3, f"the watcher looked {looks} times while the script ran"
    assert seen == set()
    text = log.read_text()
    assert "cookie" not in text and "XMLRPC" not in text and "TCP python prompt" not in text
    assert log.stat().st_mode & 0o077 == 0, oct(log.stat().st_mode)  # the owner's only
    assert (run / "trace.csv").is_file()


MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}


@pytest.mark.security
@pytest.mark.engine
@pytest.mark.requires_engine("liggghts", "mpirun")
def test_plain_openmpi_listens_the_control(tmp_path):
    # The controls: one LIGGGHTS process (MPI_Init starts orted and the TCP transport), and
    # mpirun (its out-of-band channel), both as OpenMPI sets them up by default.
    env = {k: v for k, v in os.environ.items() if not k.startswith("OMPI_MCA")} | MPI_ENV
    log = tmp_path / "out.log"
    single = ["sh", "-c", f"(echo 'print STARTED'; sleep 2) | liggghts -log none > {log} 2>&1"]  # input: stdin
    code, seen, _, _ = watch(single, tmp_path, lambda: True, env)
    assert code == 0 and "STARTED" in log.read_text()
    assert {name for name, _, _ in seen} >= {"liggghts", "orted"}, seen
    code, seen, _, _ = watch(["mpirun", "--allow-run-as-root", "-np", "2", "sleep", "2"], tmp_path, lambda: True, env)
    assert code == 0 and "mpirun" in {name for name, _, _ in seen}, seen


@pytest.mark.security
@pytest.mark.engine
@pytest.mark.requires_engine("liggghts", "mpirun")
@pytest.mark.parametrize("ranks", [1, 2])
def test_liggghts_run_listens_on_no_port(tmp_path, ranks):
    if ranks > 1 and not private_network.available():
        pytest.skip("no private network namespace on this machine (unshare --net): mpirun listens")
    run = tmp_path / "run"
    log = run / "liggghts.log"
    # 0.005 s of a drop, a few seconds with LIGGGHTS' start-up: its ranks run for several
    # looks after the first progress line
    cmd = [DAMPER, "run", str(SCENES / "single_drop.yaml"), "-e", "liggghts", "-o", str(run), "-q"]
    cmd += ["--mpi", str(ranks), "--set", "numerics.duration=0.005"]
    code, seen, looks, spaces = watch(cmd, tmp_path, logged(log, "damper_progress"), {**os.environ, **MPI_ENV})
    assert code == 0, log.read_text() if log.is_file() else "no log"
    assert looks >= 2, f"the watcher looked {looks} times while LIGGGHTS ran"
    assert seen == set()
    ours = os.readlink("/proc/self/ns/net")
    ranks_seen = {(parent, space) for name, parent, space in spaces if name == "liggghts"}
    if ranks > 1:  # mpirun and its ranks in a network namespace of their own
        assert {space for name, _, space in spaces if name == "mpirun"} - {ours}, spaces
        assert {space for parent, space in ranks_seen if parent == "mpirun"} - {ours}, spaces
        assert ours not in {space for parent, space in ranks_seen if parent == "mpirun"}, spaces
    else:
        assert ranks_seen, spaces
