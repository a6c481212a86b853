"""No engine run listens on a port (security): the real engines' process trees are watched
for listening sockets while they run.

YADE's launcher, run as the main program, starts a TCP Python prompt (ports 9000+) and an
XML-RPC server (21000+) on every interface; the adapter runs it as a module
(engines/yade/headless.py), which starts neither. The positive control runs the plain
launcher (`yade -n -x`) under the same watcher and must see both servers: the watcher can
see what it is looking for.
"""

from __future__ import annotations

import socket
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import psutil
import pytest
from conftest import SCENES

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


def watch(cmd: list[str], cwd: Path, ready: Callable[[], bool]) -> tuple[int, set, int]:
    """Run cmd, looking at its process tree every POLL s until it ends: (exit code, the
    listening sockets seen, the looks taken once `ready()` held)."""
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    root, seen, after_ready = psutil.Process(proc.pid), set(), 0
    try:
        while proc.poll() is None:
            seen |= listening(root)
            if ready():
                after_ready += 1
            time.sleep(POLL)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait()
    return proc.returncode, seen, after_ready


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
    code, seen, looks = watch(cmd, tmp_path, logged(log, "SCRIPT STARTED"))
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
    code, seen, looks = watch([*cmd, "--set", "numerics.duration=0.01"], tmp_path, logged(log, "Running script"))
    assert code == 0, log.read_text() if log.is_file() else "no log"
    assert looks >= 3, f"the watcher looked {looks} times while the script ran"
    assert seen == set()
    text = log.read_text()
    assert "cookie" not in text and "XMLRPC" not in text and "TCP python prompt" not in text
    assert log.stat().st_mode & 0o077 == 0, oct(log.stat().st_mode)  # the owner's only
    assert (run / "trace.csv").is_file()
