"""A command in a network namespace of its own, holding only a loopback interface.

OpenMPI's runtime listens while a job runs: `mpirun` (and an `orted`) on a TCP port of
every interface, IPv4 and IPv6 (ORTE's out-of-band channel binds to any address whatever
`oob_tcp_if_include` says), PMIx on a loopback port, and each rank on ports 1024+ of every
interface for its TCP transport. The LIGGGHTS adapter runs its ranks on one node, over
shared memory (`--mca btl self,vader`: no rank listens), and `mpirun` in a private network
namespace: what the runtime still listens on is reachable from no other namespace (no
other user, no other host). Linux's `unshare --net` (util-linux), with
`--map-root-user` when not root (an unprivileged user namespace); its loopback starts
down, so this module, run as a script, brings it up and then becomes the command:

    unshare --net [--map-root-user] python -I -S private_network.py mpirun ...

Only the standard library is used here (the script runs with -I -S).
"""

from __future__ import annotations

import fcntl
import os
import shutil
import socket
import struct
import subprocess
import sys
from functools import lru_cache

SIOCGIFFLAGS, SIOCSIFFLAGS, IFF_UP = 0x8913, 0x8914, 0x1
IFREQ = "16sH22x"  # struct ifreq: the interface's name, then ifr_flags in a 24-byte union


def loopback_up() -> None:
    """Bring `lo` up in this process's network namespace (it starts down in a new one)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        flags = struct.unpack(IFREQ, fcntl.ioctl(s, SIOCGIFFLAGS, struct.pack(IFREQ, b"lo", 0)))[1]
        fcntl.ioctl(s, SIOCSIFFLAGS, struct.pack(IFREQ, b"lo", flags | IFF_UP))


def wrapper() -> list[str] | None:
    """The command prefix that runs a command in a private network namespace, or None
    where this machine does not allow one (no unshare, namespaces disabled)."""
    unshare = shutil.which("unshare")
    if unshare is None:
        return None
    prefix = [unshare, "--net", *([] if os.geteuid() == 0 else ["--map-root-user"])]
    return [*prefix, sys.executable, "-I", "-S", __file__]


@lru_cache(maxsize=1)
def available() -> bool:
    """Whether `wrapper()` works here: a namespace can be made and its loopback brought up."""
    prefix = wrapper()
    if prefix is None:
        return False
    try:
        done = subprocess.run([*prefix, "true"], capture_output=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return done.returncode == 0


def isolated(cmd: list[str]) -> tuple[list[str], bool]:
    """cmd in a private network namespace if this machine allows one; (command, isolated?)."""
    prefix = wrapper()
    if prefix is None or not available():
        return cmd, False
    return [*prefix, *cmd], True


if __name__ == "__main__":
    loopback_up()
    os.execvp(sys.argv[1], sys.argv[1:])
