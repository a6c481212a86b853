"""reference_solver: the in-house reference DEM of the project (numpy + numba).

The Hertz-Mindlin law of LIGGGHTS 3.8 (``pair gran model hertz tangential history``,
optional ``rolling_friction cdt``; ``fix wall/gran`` with the same model for the six
analytic walls of a rectangular box), velocity Verlet as ``fix nve/sphere``, a box that is
fixed, free on a spring (two-way coupled) or driven harmonically, and exact per-mechanism
energy tallies.  Knows nothing of damper_analysis.

    from reference_solver import Problem, simulate
    r = simulate(Problem(...))
    r.columns["e_diss_total"]
"""

import os
import stat
import sys
import tempfile


def _writable(folder: str) -> bool:
    try:
        os.makedirs(folder, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            return True
    except OSError:
        return False


def _numba_cache() -> None:
    """numba caches the kernels (cache=True) beside these sources or in the user's cache
    folder, and refuses to compile them at import when it can write to neither (a
    read-only install run without a writable HOME): a folder of the temp dir then, this
    user's own (numba loads what it finds there: a folder someone else made is not used)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "__pycache__")
    home = os.path.join(os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "numba")
    if _writable(here) or _writable(home):
        return
    folder = os.path.join(tempfile.gettempdir(), f"numba-cache-{os.getuid()}")
    try:
        os.mkdir(folder, 0o700)
    except FileExistsError:
        pass
    st = os.lstat(folder)
    if not stat.S_ISDIR(st.st_mode) or st.st_uid != os.getuid() or st.st_mode & 0o077:
        folder = tempfile.mkdtemp(prefix="numba-cache-")  # not ours: a fresh one, no cache kept
    os.environ["NUMBA_CACHE_DIR"] = folder
    if "numba" in sys.modules:  # numba read its config already
        sys.modules["numba"].config.CACHE_DIR = folder


_numba_cache()
# numba's threading layer: OpenMP before TBB (why: solver.py, THREADING_LAYER_PRIORITY). Set
# in the environment as well as in numba.config, because numba re-reads its config from the
# environment whenever a NUMBA_* variable changes (the cache folder above, a caller's), and
# a config attribute alone then falls back to numba's default, TBB first.
os.environ.setdefault("NUMBA_THREADING_LAYER_PRIORITY", "omp tbb workqueue")

from .problem import Problem  # noqa: E402 (after the cache folder is settled)
from .restitution import achieved_restitution, law_coefficient_for_restitution  # noqa: E402
from .solver import InstabilityError, Result, simulate  # noqa: E402

__all__ = [
    "InstabilityError",
    "Problem",
    "Result",
    "achieved_restitution",
    "law_coefficient_for_restitution",
    "simulate",
]
