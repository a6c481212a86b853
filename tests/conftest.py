"""Shared fixtures: paths to the example scenes, and a loader with overrides; the
`requires_engine` mark; the tiny pipeline run once for the session; the grouping of tests
for pytest-xdist.

`@pytest.mark.requires_engine("liggghts")` (one or more executables) skips a test whose
engine is not installed, saying so, on a workstation; in CI (the `CI` environment variable
set, as `.ci/run` does) a missing engine is a failure: a CI that stays green because its
engine tests were skipped would hide exactly the coverage it exists for.

Parallel runs (`pytest -n 2`, as scripts/test.sh runs it, `--dist loadgroup`): the tests
that share a fixture wider than one test (a module's engine ensemble, the session's tiny
pipeline, the Slurm cluster) are put in one xdist group, so that they run on one worker
and the fixture is built once, never twice at the same time on two workers."""

from __future__ import annotations

import inspect
import os
import resource
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "config" / "scenes"
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
TINY = ROOT / ".test" / "config" / "config.yaml"


def in_ci() -> bool:
    """Whether this is a CI run (CI set to anything but empty, 0, false or no)."""
    return os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")


def missing_executables(*names: str) -> list[str]:
    return [n for n in names if shutil.which(n) is None]


def pytest_configure(config):
    config.addinivalue_line(
        "markers",
        "requires_engine(*executables): the test runs these programs; skipped when one is missing, "
        "a failure in CI (CI set)",
    )
    # pytest-xdist's own mark, set below on the tests that share a fixture; declared here too
    # so that a run without the plugin (-p no:xdist) does not warn about it
    config.addinivalue_line("markers", "xdist_group(name): tests that run on one xdist worker")


@pytest.hookimpl(tryfirst=True)  # before any fixture of the test is set up
def pytest_runtest_setup(item):
    for mark in item.iter_markers("requires_engine"):
        missing = missing_executables(*mark.args)
        if not missing:
            continue
        if in_ci():
            pytest.fail(f"{', '.join(missing)} not installed: in CI (CI set) every engine test must run", pytrace=False)
        pytest.skip(f"{', '.join(missing)} not installed")


# --- the grouping for pytest-xdist --------------------------------------------------------------


def _shared_fixtures(item) -> list[str]:
    """The fixtures of this project wider than one test that `item` uses (directly or
    through another fixture), named by where they are defined."""
    info = getattr(item, "_fixtureinfo", None)
    if info is None:
        return []
    names = []
    for name, defs in info.name2fixturedefs.items():
        fixture = defs[-1]
        if fixture.scope == "function":
            continue
        source = Path(inspect.getfile(fixture.func)).resolve()
        if source.is_relative_to(ROOT / "tests"):  # not pytest's own (tmp_path_factory, ...)
            names.append(f"{source.stem}.{name}")
    return names


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    """Tests that share a fixture wider than one test go into one xdist group (the
    connected components of 'uses the same fixture'), named after its first fixture."""
    parent: dict[str, str] = {}

    def find(k: str) -> str:
        while parent.setdefault(k, k) != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    uses = {item.nodeid: _shared_fixtures(item) for item in items}
    for names in uses.values():
        for other in names[1:]:
            parent[find(other)] = find(names[0])
    for item in items:
        names = uses[item.nodeid]
        if names and not any(m.name == "xdist_group" for m in item.iter_markers()):
            item.add_marker(pytest.mark.xdist_group(find(names[0])))
    if os.environ.get("PYTEST_XDIST_WORKER"):
        items[:] = longest_first(items)


def _cost_class(item) -> int:
    """0 for a `slow` test, 1 for another engine test, 2 for the rest."""
    marks = {m.name for m in item.iter_markers()}
    return 0 if "slow" in marks else 1 if "engine" in marks else 2


def longest_first(items: list) -> list:
    """The tests in the order xdist should hand them out: the slow ones, then the other
    engine tests, then the rest (a stable sort; a group's tests keep their order and share
    the class of its dearest). xdist gives a worker its next test when it is nearly done,
    so the many short tests at the end fill the gaps and the two workers end together,
    instead of one finishing on a 30 s engine test collected last (tests/test_yade.py).
    (xdist's loadgroup puts the groups, largest first, before the single tests.) Only on
    xdist's workers: a serial run keeps the collection order."""
    group_class: dict[str, int] = {}
    for item in items:
        for mark in item.iter_markers("xdist_group"):
            name = mark.kwargs.get("name", mark.args[0] if mark.args else "")
            group_class[name] = min(group_class.get(name, 2), _cost_class(item))

    def key(item) -> int:
        for mark in item.iter_markers("xdist_group"):
            return group_class[mark.kwargs.get("name", mark.args[0] if mark.args else "")]
        return _cost_class(item)

    return sorted(items, key=key)


# --- CPU per test (printed with --durations) ----------------------------------------------------
# Wall time on a shared, loaded machine says little; the CPU a test burns (its process and
# every child it waited for: the engines, Snakemake and its jobs) is what the two workers
# share. Each phase's CPU rides on its report to xdist's controller, which prints the
# dearest tests and each worker's total beside --durations' wall times.


def _cpu_seconds() -> float:
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    item.stash[_CPU_MARK] = _cpu_seconds()
    yield


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    now = _cpu_seconds()
    report = outcome.get_result()
    report.user_properties.append(("cpu_seconds", now - item.stash.get(_CPU_MARK, now)))
    item.stash[_CPU_MARK] = now
    for mark in item.iter_markers("xdist_group"):
        report.user_properties.append(("xdist_group", mark.kwargs.get("name", mark.args[0] if mark.args else "")))
        break


_CPU_MARK = pytest.StashKey[float]()
_CPU: dict[str, list] = {}  # nodeid -> [cpu s, wall s, worker, xdist group]


def pytest_runtest_logreport(report):
    props = dict(report.user_properties)
    cpu = props.get("cpu_seconds")
    if cpu is None:
        return
    entry = _CPU.setdefault(report.nodeid, [0.0, 0.0, getattr(report, "node", None), props.get("xdist_group")])
    entry[0] += cpu
    entry[1] += report.duration


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    n = config.option.durations
    if n is None or not _CPU:
        return
    tr = terminalreporter
    tr.write_sep("=", f"slowest {n} by CPU (s: cpu, wall; with the children each waited for)")
    for nodeid, (cpu, wall, _, _) in sorted(_CPU.items(), key=lambda kv: -kv[1][0])[: n or None]:
        tr.write_line(f"{cpu:8.1f} {wall:8.1f}  {nodeid}")
    workers: dict[str, list[float]] = {}
    for cpu, wall, node, _ in _CPU.values():
        name = getattr(getattr(node, "gateway", None), "id", "main")
        totals = workers.setdefault(name, [0.0, 0.0, 0])
        totals[0] += cpu
        totals[1] += wall
        totals[2] += 1
    for name, (cpu, wall, count) in sorted(workers.items()):
        tr.write_line(f"worker {name}: {count} tests, {cpu:.0f} CPU s, {wall:.0f} s of test time")
    groups: dict[str, list[float]] = {}  # each runs on one worker: the chains to balance
    for cpu, _, _, group in _CPU.values():
        if group:
            totals = groups.setdefault(group, [0.0, 0])
            totals[0] += cpu
            totals[1] += 1
    for name, (cpu, count) in sorted(groups.items(), key=lambda kv: -kv[1][0])[:10]:
        tr.write_line(f"group {name}: {count} tests, {cpu:.0f} CPU s")


def drawn_png(path: Path) -> bool:
    """Whether `path` is a PNG that decodes to a drawn figure: at least 300 x 200 pixels and
    more than 16 colours (an empty or blank canvas has one or two). What a figure shows is
    tested on its function (tests/test_figures.py); this says the pipeline wrote one."""
    import matplotlib.image
    import numpy as np

    image = matplotlib.image.imread(path)
    height, width = image.shape[:2]
    colours = np.unique(image.reshape(height * width, -1), axis=0)
    return width >= 300 and height >= 200 and len(colours) > 16


# --- fixtures -------------------------------------------------------------------------------------


@pytest.fixture
def scene_data():
    """The raw YAML of an example scene, as a mutable dict."""

    def load(name: str) -> dict:
        return yaml.safe_load((SCENES / f"{name}.yaml").read_text())

    return load


def snakemake(
    workdir: Path, *args: str, configfile: Path | None = None, timeout: float = 600
) -> subprocess.CompletedProcess:
    """The pipeline in `workdir` (its outputs there, never in the repository) with the
    local profile on 2 cores."""
    cmd = [SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "--directory", str(workdir)]
    cmd += ["--profile", str(ROOT / "profiles" / "default")]
    if configfile is not None:
        cmd += ["--configfile", str(configfile)]
    cmd += ["--cores", "2"]  # after --configfile, which takes several values
    return subprocess.run(cmd + list(args), capture_output=True, text=True, timeout=timeout)


def tiny_config(work: Path) -> Path:
    """The tiny config (.test/config/config.yaml) as the tests run it. In CI (CI set)
    skip_unavailable_engines is off: an engine that cannot run fails the pipeline instead
    of silently leaving the summary."""
    cfg = yaml.safe_load(TINY.read_text())
    if in_ci():
        cfg["skip_unavailable_engines"] = False
    path = work / "tiny_config.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


# The targets of the tiny pipeline and the engines each needs beyond the reference: rule
# all (every stage), the hypothesis study, the forced study (every engine, whatever
# skip_unavailable_engines says).
TINY_TARGETS = {"all": (), "hypotheses": (), "forced": ("liggghts", "yade")}


@pytest.fixture(scope="session")
def tiny_pipeline(tmp_path_factory) -> Path:
    """The tiny config run once for the whole session, every target in one Snakemake run in
    one directory (so that what the targets share runs once and the 2 cores stay busy),
    then its report; the working directory. A target whose engines are missing on a
    workstation is left out (its tests skip on requires_engine; in CI they fail)."""
    work = tmp_path_factory.mktemp("tiny_pipeline")
    config = tiny_config(work)
    targets = [t for t, needs in TINY_TARGETS.items() if in_ci() or not missing_executables(*needs)]
    run = snakemake(work, *targets, configfile=config, timeout=3600)  # the three targets of before: 2,700 s
    (work / "snakemake.log").write_text(run.stdout + run.stderr)
    assert run.returncode == 0, (run.stdout + run.stderr)[-5000:]
    report = snakemake(work, "--report", "report.html", configfile=config)
    assert report.returncode == 0, report.stderr[-3000:]
    return work


# The default config's dry runs, once for the session (each parses the whole plan, ~1,300 jobs):
# `all` alone (so that what is not part of it shows), and the other targets together (their
# rules are disjoint: each test reads the jobs of its own rules).
DEFAULT_CONFIG = ROOT / "config" / "config.yaml"
DEFAULT_PLANS = {"all": (), "targets": ("accuracy", "hypotheses", "forced", "stability")}


@pytest.fixture(scope="session")
def default_plan(tmp_path_factory) -> dict[str, str]:
    """{'all': the plan of rule all, 'targets': the plan of the other targets} of the
    default config, as Snakemake prints them (`-n`)."""
    work = tmp_path_factory.mktemp("default_plan")
    plans = {}
    for key, targets in DEFAULT_PLANS.items():
        out = snakemake(work, "-n", *targets, configfile=DEFAULT_CONFIG)
        assert out.returncode == 0, out.stderr[-3000:]
        plans[key] = out.stdout + out.stderr
    return plans
