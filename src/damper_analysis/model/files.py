"""Writing the package's files so that a failure names the file: a write that fails on a
full disk raises an OSError without a file name (only `open` gives one), which would reach
the user as "No space left on device" with no clue where.
"""

from __future__ import annotations

import errno
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

FULL = (errno.ENOSPC, errno.EDQUOT)  # no space left, quota exceeded
# A file system with less than this free is full for a run's purposes (the engines write
# their rows as they go; one row of a large fill is ~1 kB, a ParaView frame far more).
NEARLY_FULL_BYTES = 1 << 20


def disk_full(err: BaseException) -> bool:
    return isinstance(err, OSError) and err.errno in FULL


@contextmanager
def writing(path: str | Path) -> Iterator[None]:
    """Re-raise an OSError of the block with `path` as its file name if it has none."""
    try:
        yield
    except OSError as err:
        if err.filename is None and err.errno is not None:
            raise OSError(err.errno, err.strerror or os.strerror(err.errno), str(path)) from err
        raise


def write_text(path: str | Path, text: str) -> None:
    """Path.write_text, an error naming the file."""
    with writing(path):
        Path(path).write_text(text)


def free_bytes(folder: str | Path) -> int | None:
    """Bytes free to this user on the file system holding folder (None if unknown)."""
    try:
        st = os.statvfs(folder)
    except OSError:
        return None
    return st.f_bavail * st.f_frsize


def nearly_full(folder: str | Path) -> bool:
    free = free_bytes(folder)
    return free is not None and free < NEARLY_FULL_BYTES
