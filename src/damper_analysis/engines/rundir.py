"""A run folder is the package's own: what a run (or a render) wrote is listed in the
folder's manifest, and only that is ever cleared.

- `damper_manifest.json` lists, relative to the folder, every file and folder the package
  made there (`written`: what appeared while a run held the folder; `record` adds a file
  written after, as metrics.json) and the names the run writes (`declared`, listed before
  it writes anything, so that a run cut short by a full disk still owns its files). A
  new run clears what the manifest lists, nothing else: a file the package did not write
  is never deleted, nor a folder with such a file in it (`post/` is emptied of its
  frames, not removed wholesale).
- A folder holding files the package did not write is refused, naming them, unless
  `force` (they are then kept); even with `force`, a foreign file where the run writes
  (its outputs, anything in `post/`) or an input of the run inside what it clears is
  refused: nothing of the user's is overwritten.
- A folder written by a version of the package without manifests (it holds
  `run_scene.yaml` or `trace.json`) counts as the package's for the names the engines
  write (LEGACY_PATTERNS).
- One run at a time per folder: `.damper.lock`, an flock held while the run writes (the
  kernel releases it when the process ends, however it ends).
"""

from __future__ import annotations

import fcntl
import fnmatch
import json
import os
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Self

from damper_analysis.model.files import write_text

MANIFEST = "damper_manifest.json"
LOCK = ".damper.lock"
POST = "post"  # the ParaView folder (results/paraview.py POST): the package's only subfolder
OWN = {MANIFEST, MANIFEST + ".part", LOCK}  # the folder's own bookkeeping
MANIFEST_VERSION = 1
SHOWN = 5  # foreign files named in a refusal
# What the engines write under names that vary (a folder of a version without manifests):
LEGACY_PATTERNS = (
    "restart_forced_liggghts_*.data",  # LIGGGHTS' answer to SIGINT/SIGTERM
    f"{POST}/particles_*.vtp",
    f"{POST}/box_*.vtp",
    f"{POST}/damper.pvd",
    f"{POST}/particles.txt",
    f"{POST}/particles.dump",
)


class RunFolderError(ValueError):
    """The output folder cannot be used: it is a file, holds files the package did not
    write, holds an input the run would overwrite, or another run holds it."""


def _entries(root: Path) -> set[str]:
    """Every file and folder below root, as paths relative to it (symlinks not followed)."""
    out: set[str] = set()
    for base, dirs, files in os.walk(root):
        rel = Path(base).relative_to(root)
        for name in [*dirs, *files]:
            out.add(str(rel / name) if str(rel) != "." else name)
    return out


class RunDirectory:
    """A run's (or a render's) folder: checked, claimed, cleared of what the package wrote
    there before, filled, and its manifest kept."""

    def __init__(self, path: Path, outputs: Iterable[str], *, force: bool = False, keep: Iterable[str] = ()) -> None:
        self.path = Path(path)
        self.outputs = tuple(outputs)  # the names this run writes (files, or the post/ folder)
        self.force = force
        self.keep = {str(Path(k)) for k in keep}  # files the caller writes there itself (a job's log)
        self._lock: int | None = None
        self._before: set[str] = set()

    # -- what is in the folder
    def manifest(self, key: str = "written") -> set[str]:
        """The entries the manifest lists under key, `written` or `declared` (empty without
        one; a broken one lists nothing)."""
        try:
            data = json.loads((self.path / MANIFEST).read_text())
            return {str(Path(p)) for p in data.get(key, []) if isinstance(p, str)}
        except (OSError, ValueError, AttributeError, TypeError):
            return set()

    def legacy(self) -> bool:
        """A folder of a version of the package without manifests."""
        return not (self.path / MANIFEST).exists() and any(
            (self.path / n).is_file() for n in ("run_scene.yaml", "trace.json")
        )

    def owned(self, known_outputs: Iterable[str] = ()) -> set[str]:
        """The entries the package wrote: the manifest's, or in a folder without one that an
        earlier version wrote, those under the names the engines write."""
        if not self.path.is_dir():
            return set()
        present = _entries(self.path)
        legacy = self.legacy()
        names = {*self.outputs, *known_outputs} if legacy else self.manifest("declared")
        owned = {e for e in present if e in names and not (self.path / e).is_dir()}
        if legacy or POST in names:
            owned |= {e for e in present if any(fnmatch.fnmatchcase(e, p) for p in LEGACY_PATTERNS)}
            owned |= {POST} & present
        if not legacy:
            owned |= self.manifest() & present
        return owned | (OWN & present)

    def foreign(self, known_outputs: Iterable[str] = ()) -> list[str]:
        """The files the package did not write (folders that hold only the package's files
        are not listed), sorted."""
        if not self.path.is_dir():
            return []
        owned = self.owned(known_outputs) | self.keep
        out = []
        for entry in _entries(self.path):
            if entry in owned or ((self.path / entry).is_dir() and not (self.path / entry).is_symlink()):
                continue
            out.append(entry)
        return sorted(out)

    def writes(self, entry: str) -> bool:
        """Whether the run writes at `entry` (an output name, or anything in post/)."""
        top = Path(entry).parts[0]
        return entry in self.outputs or (top == POST and POST in self.outputs) or entry in OWN

    # -- the checks
    def check(self, inputs: Iterable[str | Path] = (), known_outputs: Iterable[str] = ()) -> None:
        """Refuse the folder (RunFolderError, nothing touched) if it is a file, holds files
        the package did not write (unless force), a foreign file where the run writes, or
        an input of the run (the scene first) where the run writes or clears."""
        if self.path.exists() and not self.path.is_dir():
            raise RunFolderError(f"output folder {self.path}: is a file, not a folder")
        if not self.path.exists():
            return
        root = self.path.resolve()
        owned = self.owned(known_outputs)
        for k, given in enumerate(inputs):
            src = Path(given).resolve()
            if root in src.parents:
                entry = str(src.relative_to(root))
                if entry in owned or self.writes(entry):
                    raise RunFolderError(
                        f"output folder {self.path}: holds the input {'scene' if k == 0 else 'file'} {given}, "
                        "which the run would overwrite or clear; write into another folder"
                    )
        foreign = self.foreign(known_outputs)
        collide = [e for e in foreign if self.writes(e)]
        if collide:
            raise RunFolderError(
                f"output folder {self.path}: holds {self._some(collide)} where the run writes, which damper did "
                f"not write (not in {MANIFEST}); move them away or write into another folder"
            )
        if foreign and not self.force:
            raise RunFolderError(
                f"output folder {self.path}: holds {self._some(foreign)}, which damper did not write (not in "
                f"{MANIFEST}); write into a new or empty folder, or pass --force to run beside them (they are kept)"
            )

    @staticmethod
    def _some(entries: list[str]) -> str:
        if len(entries) == 1:
            return entries[0]
        more = f" and {len(entries) - SHOWN} more" if len(entries) > SHOWN else ""
        return f"{len(entries)} files ({', '.join(entries[:SHOWN])}{more})"

    # -- the run's hold on the folder
    @contextmanager
    def claimed(self, inputs: Iterable[str | Path] = (), known_outputs: Iterable[str] = ()) -> Iterator[Self]:
        """Hold the folder for one run: lock it (refused if another run holds it), check it,
        clear what the package wrote before, start a new manifest; on the way out, whatever
        happened, list in it what appeared, and unlock."""
        self.check(inputs, known_outputs)
        self.path.mkdir(parents=True, exist_ok=True)
        self._acquire()
        try:
            self.check(inputs, known_outputs)  # again, under the lock
            self._clear(self.owned(known_outputs))
            self._before = _entries(self.path)
            self._write_manifest(set(), set(self.outputs))
            failed = False
            try:
                yield self
            except BaseException:
                failed = True
                raise
            finally:
                try:
                    self._write_manifest(self.manifest() | (_entries(self.path) - self._before))
                except OSError:  # a full disk: the run's own error says more, if it has one
                    if not failed:
                        raise
        finally:
            self._release()

    def record(self, *names: str) -> None:
        """Add files written into the folder after the run (metrics.json) to its manifest."""
        self._write_manifest(self.manifest() | {str(Path(n)) for n in names})

    def _acquire(self) -> None:
        fd = os.open(self.path / LOCK, os.O_RDWR | os.O_CREAT, 0o600)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 64, 0).decode(errors="replace").strip() or "unknown"
            os.close(fd)
            raise RunFolderError(
                f"output folder {self.path}: another damper run is writing into it (pid {holder}); "
                "wait for it to end or write into another folder"
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self._lock = fd

    def _release(self) -> None:
        if self._lock is not None:
            os.close(self._lock)  # closing releases the flock
            self._lock = None

    def _clear(self, owned: set[str]) -> None:
        """Remove the package's files, then its folders left empty (deepest first)."""
        for entry in sorted(owned - OWN, key=lambda e: -len(Path(e).parts)):
            target = self.path / entry
            if target.is_symlink() or target.is_file():
                target.unlink(missing_ok=True)
            elif target.is_dir():
                try:
                    target.rmdir()
                except OSError:  # holds something the package did not write: kept
                    pass
        post = self.path / POST
        if post.is_dir() and not post.is_symlink() and POST in owned:
            for sub in sorted(post.rglob("*"), key=lambda p: -len(p.parts)):
                if sub.is_dir() and not any(sub.iterdir()):
                    sub.rmdir()
            if not any(post.iterdir()):
                post.rmdir()

    def _write_manifest(self, written: set[str], declared: set[str] | None = None) -> None:
        """Write the manifest (atomically); `declared` None keeps the current one's."""
        declared = self.manifest("declared") if declared is None else declared
        data = {"version": MANIFEST_VERSION, "declared": sorted(declared), "written": sorted(written - OWN)}
        part = self.path / (MANIFEST + ".part")
        write_text(part, json.dumps(data, indent=1) + "\n")
        os.replace(part, self.path / MANIFEST)
