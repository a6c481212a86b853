"""Running an external engine: output to a log file, failures quoted with the log's path,
and an engine that never outlives the damper process that started it.

- The engine writes straight into its log file (no pipe through this process), line
  buffered where the engine allows it (`stdbuf -oL` for a C program, PYTHONUNBUFFERED for
  YADE's Python): whatever becomes of this process, the log holds what the engine printed.
  This process follows the log for progress and error lines.
- The engine runs in a process group of its own (an `mpirun` with its ranks is one group).
  SIGINT, SIGTERM and SIGHUP sent to this process are forwarded to that group, which is
  killed (SIGKILL) if it has not ended within GRACE_SECONDS; EngineInterrupted is raised.
  Any other way out of run_logged (an exception, a timeout) kills the group too.
- If this process dies without a chance to clean up (SIGKILL, a crash), a watchdog shell
  started beside the engine, in its own session, sees the pipe from this process close and
  kills the engine's group.
- A wall-clock timeout is checked every POLL_SECONDS, whether or not the engine prints.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import threading
import time
from abc import abstractmethod
from collections.abc import Callable, Sequence
from pathlib import Path
from types import FrameType
from typing import ClassVar, NoReturn

from damper_analysis.engines.base import Engine, EngineError, Execution, Progress, RunPlan

POLL_SECONDS = 0.1
GRACE_SECONDS = 1.0  # after the forwarded signal, before SIGKILL
FORWARDED = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
# The watchdog: waits on its stdin (a pipe from this process); "done" means the engine
# ended normally, anything else (end of file: this process is gone) kills the group.
WATCHDOG = 'read line; [ "$line" = done ] || kill -KILL "-$1" 2>/dev/null'


class EngineInterrupted(KeyboardInterrupt):
    """This process was asked to stop (SIGINT, SIGTERM, SIGHUP) while an engine ran; the
    engine's processes are stopped. Not an EngineError: nothing may retry after it."""

    def __init__(self, signum: int, log: Path | None = None):
        self.signum, self.log = signum, log
        name = signal.Signals(signum).name
        super().__init__(f"interrupted ({name})" + (f"; log: {log}" if log else ""))

    @property
    def exit_code(self) -> int:
        """128 + the signal number, as a shell reports a process ended by that signal."""
        return 128 + self.signum


class EngineTimeout(EngineError):
    """The engine ran longer than its wall-clock timeout and was stopped."""


def engine_environment() -> dict[str, str]:
    """This process's environment without SLURM_* variables. Inside a Slurm job step,
    OpenMPI sees SLURM_STEP_ID, takes a plain `liggghts` (or a `mpirun` it starts) for an
    srun-launched rank and aborts in MPI_Init; the engine must start as on a workstation."""
    return {k: v for k, v in os.environ.items() if not k.startswith("SLURM_")}


def prepare_job_environment(threads: int, mpi: int) -> None:
    """Set up this process's environment for one pipeline job before an engine starts:
    numba's threads no more than the job's cores, and, inside a Slurm job, OpenMPI
    without its Slurm support for a multi-rank run. The slurm executor plugin strips the
    SLURM_* allocation variables that support reads, so `mpirun` (started by the
    LIGGGHTS adapter) would abort; without it the ranks start on the job's own node
    (single-node MPI, the allocation's cgroup still bounds the cores)."""
    os.environ.setdefault("NUMBA_NUM_THREADS", str(threads))
    if "SLURM_JOB_ID" in os.environ and mpi > 1:
        os.environ.setdefault("OMPI_MCA_ras", "^slurm")
        os.environ.setdefault("OMPI_MCA_plm", "^slurm")


def last_error_line(log: Path, markers: Sequence[str]) -> str | None:
    """The last line of the log that contains one of the markers (an engine's error line)."""
    if not log.is_file():
        return None
    found = None
    for line in log.read_text(errors="replace").splitlines():
        if any(m in line for m in markers):
            found = line.strip()
    return found


def _line_buffered(cmd: list[str]) -> list[str]:
    """cmd under `stdbuf -oL -eL` when coreutils has it: a C engine's stdio then writes
    each line as it is printed, so a log is complete up to the moment the engine died."""
    stdbuf = shutil.which("stdbuf")
    return [stdbuf, "-oL", "-eL", *cmd] if stdbuf else cmd


def _kill_group(pgid: int, sig: int) -> None:
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def _descendants(pid: int) -> list[int]:
    """Every process below pid (OpenMPI puts its ranks in sessions of their own, out of
    reach of the group's signal)."""
    parent: dict[int, int] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                stat = Path(f"/proc/{entry}/stat").read_text()
            except OSError:
                continue
            parent[int(entry)] = int(stat[stat.rindex(")") + 2 :].split()[1])
    found, frontier = [], [pid]
    while frontier:
        kids = [p for p, pp in parent.items() if pp in frontier]
        found += kids
        frontier = kids
    return found


def _stop(proc: subprocess.Popen, first: int) -> None:
    """Send `first` to the engine's group, then SIGKILL to it and to every process below
    the engine if they have not ended in GRACE_SECONDS."""
    if proc.poll() is None:
        below = _descendants(proc.pid)
        _kill_group(proc.pid, first)
        try:
            proc.wait(GRACE_SECONDS)
        except subprocess.TimeoutExpired:
            pass
        below += _descendants(proc.pid) if proc.poll() is None else []
        for pid in below:
            try:
                os.kill(pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
    _kill_group(proc.pid, signal.SIGKILL)  # the leader and anything left in its group
    proc.wait()


class _LogFollower:
    """Complete lines appended to a log since the last look."""

    def __init__(self, log: Path):
        self.file, self.rest = open(log, "rb"), b""  # closed by close()

    def lines(self) -> list[str]:
        chunk = self.file.read()
        if not chunk:
            return []
        parts = (self.rest + chunk).split(b"\n")
        self.rest = parts.pop()
        return [p.decode(errors="replace") + "\n" for p in parts]

    def close(self) -> list[str]:
        tail = self.lines() + ([self.rest.decode(errors="replace")] if self.rest else [])
        self.file.close()
        return tail


def run_logged(
    cmd: Sequence[str],
    *,
    cwd: Path,
    log: Path,
    markers: Sequence[str],
    timeout: float | None = None,
    env: dict | None = None,
    on_line: Callable[[str], None] | None = None,
) -> float:
    """Run cmd in cwd with stdout+stderr to log; returns wall-clock seconds.

    Raises EngineError quoting the engine's last error line (found by `markers`) and naming
    the log, if the process fails or prints an error line; EngineTimeout after `timeout`
    seconds; EngineInterrupted if this process receives SIGINT, SIGTERM or SIGHUP. In
    every case but success the engine's whole process group is killed before it returns."""
    if shutil.which(cmd[0], path=(env or os.environ).get("PATH")) is None:
        raise EngineError(f"cannot start {cmd[0]}: not found (not installed, or not on PATH)", log)
    start = time.perf_counter()
    env = dict(engine_environment() if env is None else env, PYTHONUNBUFFERED="1")
    handlers = _forward_signals(log)
    proc = watchdog = follower = None
    finished = False
    try:
        # The log is the owner's only (0600): an engine prints what it is given and where it
        # runs, and a log is kept in shared result folders.
        fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        os.fchmod(fd, 0o600)  # a previous run's log keeps no wider mode
        with open(fd, "wb", buffering=0) as out:
            try:
                proc = subprocess.Popen(
                    _line_buffered(list(cmd)),
                    cwd=cwd,
                    stdout=out,
                    stderr=subprocess.STDOUT,
                    stdin=subprocess.DEVNULL,
                    env=env,
                    start_new_session=True,  # its own process group: killpg reaches mpirun's ranks
                )
            except OSError as err:
                raise EngineError(f"cannot start {cmd[0]}: {err.strerror}", log) from None
        watchdog = subprocess.Popen(
            ["sh", "-c", WATCHDOG, "damper-watchdog", str(proc.pid)],
            stdin=subprocess.PIPE,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,  # a Ctrl-C to the terminal's group must not end it first
        )
        follower = _LogFollower(log)
        while True:
            try:
                code = proc.wait(POLL_SECONDS)
            except subprocess.TimeoutExpired:
                code = None
            for line in follower.lines():
                if on_line is not None:
                    on_line(line)
            if code is not None:
                break
            if timeout is not None and time.perf_counter() - start > timeout:
                raise EngineTimeout(
                    f"{cmd[0]} timed out: still running after {timeout:g} s (the run's timeout); stopped", log
                )
        finished = True
    finally:
        _ignore_signals(handlers)  # a second Ctrl-C must not cut the clean-up short
        try:
            if proc is not None:
                if finished:
                    _kill_group(proc.pid, signal.SIGKILL)  # anything the engine left behind
                else:
                    _stop(proc, _PENDING.get(threading.get_ident(), signal.SIGTERM))
            if follower is not None:
                for line in follower.close():
                    if on_line is not None and finished:
                        on_line(line)
            if watchdog is not None:
                watchdog.communicate(b"done\n")
        finally:
            _restore_signals(handlers)
    seconds = time.perf_counter() - start
    quoted = last_error_line(log, markers)
    if code < 0:
        raise EngineError(f"{cmd[0]} was killed by {signal.Signals(-code).name}: {quoted or 'no error line'}", log)
    if code != 0 or quoted:
        raise EngineError(f"{cmd[0]} failed (exit code {code}): {quoted or 'no error line in the log'}", log)
    return seconds


class ProcessEngine(Engine):
    """An engine that runs as its own process on the written inputs (LIGGGHTS, YADE): one
    `execute` for all of them. An adapter gives the command, the log's name, the markers of
    an error line, how to read its progress from a printed line, and how to name a failure
    the engine reports (e.g. a blow-up)."""

    executable: ClassVar[str]  # the program, looked up on PATH
    log_name: ClassVar[str]
    error_markers: ClassVar[tuple[str, ...]] = ("ERROR",)

    def installed(self) -> bool:
        return shutil.which(self.executable) is not None

    @abstractmethod
    def command(self, plan: RunPlan) -> list[str]:
        """The command line, run in the run directory."""

    def environment(self) -> dict[str, str]:
        """The environment the engine runs in."""
        return engine_environment()

    def progress_of(self, line: str, plan: RunPlan) -> float | None:
        """The fraction of the run done, if `line` reports it."""
        return None

    def failure(self, err: EngineError, log: Path) -> EngineError:
        """The error to raise for a failed process (default: as run_logged reports it)."""
        return err

    def execute(self, plan: RunPlan, outdir: Path, progress: Progress | None) -> Execution:
        log = Path(outdir) / self.log_name

        def on_line(line: str) -> None:
            if progress is not None:
                fraction = self.progress_of(line, plan)
                if fraction is not None:
                    progress(min(1.0, fraction))

        try:
            seconds = run_logged(
                self.command(plan),
                cwd=Path(outdir),
                log=log,
                markers=self.error_markers,
                timeout=plan.options.get("timeout"),
                env=self.environment(),
                on_line=on_line,
            )
        except EngineTimeout:
            raise  # stopped by its timeout: not the engine's own failure
        except EngineError as err:
            raise self.failure(err, log) from None
        return Execution(seconds=seconds, log=log)


# The signal that interrupted run_logged, per thread, forwarded to the engine first.
_PENDING: dict[int, int] = {}


def _forward_signals(log: Path) -> dict | None:
    """Handlers that raise EngineInterrupted (the `finally` of run_logged then forwards the
    signal and kills the group); None off the main thread, where signals cannot be caught."""
    if threading.current_thread() is not threading.main_thread():
        return None

    def interrupt(signum: int, frame: FrameType | None) -> NoReturn:
        _PENDING[threading.get_ident()] = signum
        raise EngineInterrupted(signum, log)

    return {s: signal.signal(s, interrupt) for s in FORWARDED}


def _ignore_signals(handlers: dict | None) -> None:
    if handlers is not None:
        for s in handlers:
            signal.signal(s, signal.SIG_IGN)


def _restore_signals(handlers: dict | None) -> None:
    if handlers is not None:
        for s, old in handlers.items():
            signal.signal(s, old)
    _PENDING.pop(threading.get_ident(), None)
