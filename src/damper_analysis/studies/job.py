"""What every workflow script does around its work: print into its Snakemake log, and turn
an expected failure into one line (in the log and on the terminal) and exit code 1.

    from damper_analysis.studies.job import logged
    with logged(snakemake):
        ...            # the script's work; print() goes to snakemake.log[0]

Unexpected errors keep their traceback (in the log): they are defects, not bad input.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from damper_analysis.engines.base import EngineError, EngineOptionError
from damper_analysis.engines.process import EngineInterrupted
from damper_analysis.engines.rundir import RunFolderError
from damper_analysis.model.files import disk_full
from damper_analysis.model.scene import SceneError
from damper_analysis.model.yamlio import YamlError
from damper_analysis.results.trace import TraceError
from damper_analysis.studies.tables import StudyError

EXPECTED = (EngineError, EngineOptionError, SceneError, StudyError, TraceError, YamlError, RunFolderError)


def own_files(snakemake: Any, rundir: str | Path) -> tuple[str, ...]:
    """The job's own files inside its run folder (its Snakemake log), relative to it: the
    run keeps them (Engine.run's `keep`), they are not the user's nor the run's."""
    root = Path(rundir).resolve()
    inside = [Path(p).resolve() for p in snakemake.log]
    return tuple(os.path.relpath(p, root) for p in inside if root in p.parents)


@contextlib.contextmanager
def logged(snakemake: Any, what: str | None = None) -> Iterator[None]:
    """Redirect stdout and stderr to the job's log for the block; an expected failure is
    reported as `<rule> <what> failed: <message>` and ends the job with exit code 1."""
    label = " ".join(x for x in (snakemake.rule, what) if x)
    terminal = sys.__stderr__
    with open(snakemake.log[0], "w", buffering=1) as log:
        with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
            try:
                yield
            except EXPECTED as err:
                message = f"{label} failed: {err}"
                print(message)
                if terminal is not None:
                    print(message, file=terminal)
                raise SystemExit(1) from None
            except OSError as err:
                if not disk_full(err):
                    raise
                message = f"{label} failed: disk full: cannot write {err.filename} ({err.strerror})"
                print(message)
                if terminal is not None:
                    print(message, file=terminal)
                raise SystemExit(1) from None
            except EngineInterrupted as err:  # Snakemake cancelled the job: the engine is stopped
                print(f"{label}: {err}")
                raise SystemExit(err.exit_code) from None
