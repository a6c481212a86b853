"""Mutation check: do the tests catch a wrong engine or a wrong number? (project issue 17, 31)

Each mutation breaks the reference solver, an engine adapter or the analysis layer in one
small way of the kind a real slip would be (a wrong sign in the tangential damping, a
factor 2 in the wall stiffness, a dropped dissipation tally; a window of 2 periods for 3,
a linear for a logarithmic interpolation, an absolute tolerance for a relative one, `all`
for `any`, a swapped pair, a missing normalisation). For each one this script

1. copies the tree (the files git tracks, as they are on disk) into a temporary directory,
   never touching the working tree;
2. applies the mutation: every pattern must occur exactly once in its file, otherwise the
   script stops, naming the mutation and the file (the code moved on: update the pattern);
3. runs every test selection listed for it against the copy (PYTHONPATH puts the copy's
   src/ and reference_solver/ first; its templates/ and config/ are linked into the
   copied package so that importlib.resources reads the mutated ones);
4. records which tests of each selection failed.

First the unmutated copy runs every selection: it must pass, or nothing a mutation
"catches" would mean anything. A pytest that does not start (a usage error, a collection
error, no test selected, no report) is an error of the script, never a catch. It prints a
table mutation -> tests that failed, selection by selection, and exits non-zero if a
mutation was not caught by any selection or a pattern no longer matches. Not part of the
default test run (it runs each engine's tests once per mutation: about an hour of CPU on
2 cores; the analysis mutations take seconds each). Measured with --first-failure and
without tests/test_agreement.py: the 14 analysis mutations 255 CPU s, the 4 LIGGGHTS ones
410, the 5 of the reference 552 (baselines included).

    .venv/bin/python tests/mutation/run_mutations.py            # all mutations
    .venv/bin/python tests/mutation/run_mutations.py --check    # patterns only (seconds)
    .venv/bin/python tests/mutation/run_mutations.py --only ref_wall_stiffness_x2 lig_box_force_sign
    .venv/bin/python tests/mutation/run_mutations.py --layer analysis   # the analysis mutations only
    .venv/bin/python tests/mutation/run_mutations.py --first-failure --without tests/test_agreement.py

On a CPU budget: `--first-failure` stops each mutated selection at its first failing test
(pytest -x: the table then names that test, not every one the selection would fail; the
baseline still runs every selection whole), and `--without PATH` leaves out the selections
that name PATH (tests/test_agreement.py, the dearest: ~2 CPU min a run); a mutation left
with no selection is an error.
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PYTHON = Path(sys.executable)

# Test selections (pytest arguments, relative to the tree's root).
REFERENCE = ["tests/test_reference_contact.py", "tests/test_reference_energy.py"]
REFERENCE_STABILITY = ["tests/stability/test_reference_stability.py", "-k", "second_order or overridden or refused"]
LIGGGHTS = ["tests/test_liggghts.py", "-m", "engine"]
YADE = ["tests/test_yade.py", "-m", "engine"]
YADE_UNIT = ["tests/test_yade.py", "-m", "not engine"]
AGREEMENT = ["tests/test_agreement.py"]
AGREEMENT_TAIL = ["tests/test_agreement_tail.py"]  # past the knee; reference and LIGGGHTS
# the analysis layer: synthetic traces and hand-made tables, no engine (seconds)
ANALYSIS = ["tests/test_analysis.py"]
METRICS = ["tests/test_metrics.py", "tests/test_envelope.py"]
HYPOTHESES = ["tests/test_hypotheses.py", "-m", "not slow", "-k", "not target_plans"]  # no dry run


@dataclass(frozen=True)
class Mutation:
    name: str
    what: str
    edits: tuple[tuple[str, str, str], ...]  # (file, exact old text, new text)
    tests: tuple[tuple[str, ...], ...]  # pytest argument lists, run one after the other
    notes: str = ""

    @property
    def layer(self) -> str:
        return "analysis" if self.name.startswith(ANALYSIS_PREFIXES) else "engine"


def m(name, what, edits, *tests, notes=""):
    return Mutation(name, what, tuple(edits), tuple(tuple(t) for t in tests), notes)


MUTATIONS = [
    # ---- the reference solver -----------------------------------------------------------
    m(
        "ref_tangential_damping_sign",
        "reference: tangential dashpot with the wrong sign (pushes along the sliding velocity)",
        [
            (
                "reference_solver/contact.py",
                "        fd1 = -gammat * vt1\n        fd2 = -gammat * vt2\n        fd3 = -gammat * vt3\n",
                "        fd1 = gammat * vt1\n        fd2 = gammat * vt2\n        fd3 = gammat * vt3\n",
            )
        ],
        REFERENCE,
        AGREEMENT,
        AGREEMENT_TAIL,
    ),
    m(
        "ref_wall_stiffness_x2",
        "reference: particle-wall contact stiffness doubled (2 Y* in the wall's Hertz law)",
        [
            (
                "reference_solver/solver.py",
                "yeff_wall, geff_wall = effective_moduli(amat, prm.a_wall, bmat, prm.b_wall)",
                "yeff_wall, geff_wall = effective_moduli(0.5 * amat, 0.5 * prm.a_wall, bmat, prm.b_wall)",
            )
        ],
        REFERENCE,
    ),
    m(
        "ref_dropped_wall_slip_tally",
        "reference: Coulomb slip on the walls not tallied",
        [
            (
                "reference_solver/kernels.py",
                "                    slip_pw += slip\n",
                "                    pass  # mutation\n",
            )
        ],
        REFERENCE,
        REFERENCE_STABILITY,
    ),
    m(
        "ref_box_reaction_sign",
        "reference: the particles' wall reactions act on the box with the wrong sign",
        [
            (
                "reference_solver/kernels.py",
                "fb = -prm.box_stiffness * box[B_X] + box[B_REACT]",
                "fb = -prm.box_stiffness * box[B_X] - box[B_REACT]",
            )
        ],
        REFERENCE,
        AGREEMENT,
        AGREEMENT_TAIL,
    ),
    m(
        "ref_restitution_mapping_clipped",
        "reference adapter: the particle-wall restitution mapped for a clipped law (YADE's), not LIGGGHTS'",
        [
            (
                "src/damper_analysis/engines/reference.py",
                "e_pw = law_coefficient(rest.particle_wall)",
                "e_pw = law_coefficient(rest.particle_wall, clip=True)",
            )
        ],
        ["tests/test_accuracy.py", "-k", "restitution"],
        AGREEMENT,
        AGREEMENT_TAIL,
    ),
    # ---- LIGGGHTS ---------------------------------------------------------------------------
    m(
        "lig_box_force_sign",
        "LIGGGHTS: the particles' force on the box with the wrong sign (+c_wall_force)",
        [
            (
                "templates/liggghts/box_free.j2",
                "{{ m.drive_term(box) }}-c_wall_force",
                "{{ m.drive_term(box) }}+c_wall_force",
            )
        ],
        LIGGGHTS,
        AGREEMENT,
        AGREEMENT_TAIL,
    ),
    m(
        "lig_wall_youngs_x2",
        "LIGGGHTS: the wall's Young's modulus doubled in the deck",
        [
            (
                "src/damper_analysis/engines/liggghts/deck.py",
                '"youngs": [m.E for m in mats],',
                '"youngs": [m.E * (2.0 if i == types["wall_type"] - 1 else 1.0) for i, m in enumerate(mats)],',
            )
        ],
        LIGGGHTS,
        AGREEMENT,
        AGREEMENT_TAIL,
    ),
    m(
        "lig_restitution_mapping_clipped",
        "LIGGGHTS: coefficientRestitution mapped for a clipped law (YADE's)",
        [
            (
                "src/damper_analysis/engines/liggghts/types.py",
                '"coefficientRestitution": law_coefficient(r.particle_wall)}',
                '"coefficientRestitution": law_coefficient(r.particle_wall, clip=True)}',
            )
        ],
        LIGGGHTS,
        AGREEMENT,
        AGREEMENT_TAIL,
    ),
    m(
        "lig_dropped_damper_tally",
        "LIGGGHTS: the damper's dissipation left out of e_diss_total",
        [
            (
                "src/damper_analysis/engines/liggghts/reader.py",
                '    if "e_diss_damper" in table:\n        total += table["e_diss_damper"].to_numpy()\n',
                '    if "e_diss_damper" in table:\n        pass  # mutation\n',
            )
        ],
        LIGGGHTS,
        AGREEMENT,
        AGREEMENT_TAIL,
    ),
    # ---- YADE -------------------------------------------------------------------------------
    m(
        "yade_tangential_damping_sign",
        "YADE: negative tangential damping ratio betas",
        [
            (
                "src/damper_analysis/engines/yade/contact.py",
                "    return damping_ratio(law_coefficient(e))\n",
                "    return -damping_ratio(law_coefficient(e))\n",
            )
        ],
        YADE,
        AGREEMENT,
    ),
    m(
        "yade_wall_stiffness_x2",
        "YADE: the effective wall material gives twice the sphere-on-plane stiffness",
        [
            (
                "src/damper_analysis/engines/yade/contact.py",
                "    a = (cp + cw) / math.sqrt(2.0) - cp\n    b = (sp + sw) / math.sqrt(2.0) - sp\n",
                "    a = (cp + cw) / (2 * math.sqrt(2.0)) - cp\n    b = (sp + sw) / (2 * math.sqrt(2.0)) - sp\n",
            )
        ],
        YADE_UNIT,
        YADE,
    ),
    m(
        "yade_dropped_friction_tally",
        "YADE: Coulomb slip (frictionDissipation) left out of e_diss_total",
        [
            (
                "src/damper_analysis/engines/yade/reader.py",
                "    present = [c for c in MECHANISMS if c in table.columns]\n",
                '    present = [c for c in MECHANISMS if c in table.columns and c != "e_diss_friction"]\n',
            )
        ],
        YADE,
        AGREEMENT,
    ),
    m(
        "yade_restitution_mapping_unclipped",
        "YADE: betan from the unclipped law (LIGGGHTS'), ignoring that YADE clips the normal force",
        [
            (
                "src/damper_analysis/engines/yade/contact.py",
                "    return damping_ratio(law_coefficient(e, clip=True))\n",
                "    return damping_ratio(law_coefficient(e))\n",
            )
        ],
        YADE,
    ),
    m(
        "yade_box_spring_sign",
        "YADE: the box spring pushes away from equilibrium",
        [
            (
                "templates/yade/spring.py.j2",
                "    f = -K * (x + (n - 1) * DT * v / 2",
                "    f = K * (x + (n - 1) * DT * v / 2",
            )
        ],
        YADE,
    ),
]

# ---- the analysis layer (issue 31): the numbers every engine's runs are judged by ------------
ANALYSIS_PREFIXES = ("metrics_", "envelope_", "calibration_", "aggregate_", "hyp_", "forced_")

ANALYSIS_MUTATIONS = [
    m(
        "metrics_window_2_periods",
        "metrics: the energy dissipated in the first 2 periods read as the first 3",
        [
            (
                "src/damper_analysis/results/metrics.py",
                '_value_at(t, tab["e_diss_total"].to_numpy(), 3 * T)',
                '_value_at(t, tab["e_diss_total"].to_numpy(), 2 * T)',
            )
        ],
        ANALYSIS,
        METRICS,
    ),
    m(
        "metrics_period_is_the_half_period",
        "metrics: the period taken as the mean spacing of zero crossings (a half period)",
        [
            (
                "src/damper_analysis/results/metrics.py",
                "return float(2 * np.mean(np.diff(tc)))",
                "return float(np.mean(np.diff(tc)))",
            )
        ],
        ANALYSIS,
        METRICS,
    ),
    m(
        "envelope_crossing_linear",
        "envelope: the crossing interpolated linearly in amplitude, not in log amplitude",
        [
            (
                "src/damper_analysis/results/envelope.py",
                "return float(t0 + math.log(a0 / limit) / math.log(a0 / a1) * (t1 - t0))",
                "return float(t0 + (a0 - limit) / (a0 - a1) * (t1 - t0))",
            )
        ],
        ANALYSIS,
        METRICS,
    ),
    m(
        "envelope_crossing_first_dip",
        "envelope: the crossing after the first peak below the threshold, not for good",
        [
            (
                "src/damper_analysis/results/envelope.py",
                "    above = np.flatnonzero(ap >= limit)\n    last = above[-1]\n",
                "    above = np.flatnonzero(ap >= limit)\n    last = int(np.argmax(ap < limit)) - 1 if np.any(ap < limit) else above[-1]\n",
            )
        ],
        ANALYSIS,
        METRICS,
    ),
    m(
        "envelope_quadratic_loss",
        "envelope: the two-regime fit by plain least squares (the robust soft-L1 loss dropped)",
        [("src/damper_analysis/results/envelope.py", 'loss="soft_l1",', 'loss="linear",')],
        ANALYSIS,
        METRICS,
    ),
    m(
        "calibration_absolute_tolerance",
        "calibration: converged within an absolute tolerance (s), not a relative one",
        [
            (
                "src/damper_analysis/studies/calibration.py",
                "converged = best.finite and abs(best.mean - target) <= tolerance * target",
                "converged = best.finite and abs(best.mean - target) <= tolerance",
            )
        ],
        ANALYSIS,
    ),
    m(
        "calibration_standard_error_not_over_n",
        "calibration: the standard error of the mean not divided by n (the seeds' std)",
        [
            (
                "src/damper_analysis/studies/calibration.py",
                "return math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v))",
                "return math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))",
            )
        ],
        ANALYSIS,
    ),
    m(
        "aggregate_std_over_n",
        "aggregate: the decay time's seed spread with n, not n - 1 (population, not sample)",
        [
            (
                "src/damper_analysis/studies/aggregate.py",
                'row["decay_time_std"] = float(ok.std(ddof=1)) if len(ok) > 1 else math.nan',
                'row["decay_time_std"] = float(ok.std()) if len(ok) > 1 else math.nan',
            )
        ],
        ANALYSIS,
    ),
    m(
        "aggregate_balance_mean",
        "aggregate: a case's balance residual the mean over seeds, not the worst seed",
        [
            (
                "src/damper_analysis/studies/aggregate.py",
                'row["balance_residual_max"] = float(g["balance_residual_max"].max())',
                'row["balance_residual_max"] = float(g["balance_residual_max"].mean())',
            )
        ],
        ANALYSIS,
    ),
    m(
        "hyp_any_faster_all",
        "hypotheses: any_faster supported only when every sweep point is faster (all for any)",
        [
            (
                "src/damper_analysis/studies/hypotheses/verdicts.py",
                '    if "supported" in states:\n        return "supported", f"best {best.text()}"',
                '    if all(v == "supported" for v in states):\n        return "supported", f"best {best.text()}"',
            )
        ],
        ANALYSIS,
        HYPOTHESES,
    ),
    m(
        "hyp_overall_any_supported",
        "hypotheses: a set's overall verdict supported when any test is (any for all)",
        [
            (
                "src/damper_analysis/studies/hypotheses/verdicts.py",
                'return "supported" if states and all(v == "supported" for v in states) else "not resolved"',
                'return "supported" if states and any(v == "supported" for v in states) else "not resolved"',
            )
        ],
        ANALYSIS,
        HYPOTHESES,
    ),
    m(
        "hyp_rms_log_swapped_paper_ratio",
        "hypotheses: rms_log with the paper's ratio upside down (a swapped pair)",
        [
            (
                "src/damper_analysis/studies/hypotheses/scores.py",
                "math.log(means[c] / means[fit]) - math.log(paper[c] / paper[fit])",
                "math.log(means[c] / means[fit]) - math.log(paper[fit] / paper[c])",
            )
        ],
        ANALYSIS,
        HYPOTHESES,
    ),
    m(
        "hyp_headline_any_study",
        "hypotheses: the fit made the headline when any study (not every one) has half the spread",
        [
            (
                "src/damper_analysis/studies/hypotheses/scores.py",
                "ok = ok and fit <= 0.5 * cross",
                "ok = ok or fit <= 0.5 * cross",
            )
        ],
        ANALYSIS,
        HYPOTHESES,
    ),
    m(
        "forced_reference_energy_without_half",
        "forced: the loss factor's reference energy m (A omega)^2, the 1/2 missing",
        [
            (
                "src/damper_analysis/results/forced.py",
                "return 0.5 * self.fill_mass * (self.amplitude * self.omega) ** 2",
                "return self.fill_mass * (self.amplitude * self.omega) ** 2",
            )
        ],
        METRICS,
        ["tests/test_forced.py", "-m", "not engine"],
    ),
]

MUTATIONS = MUTATIONS + ANALYSIS_MUTATIONS


# --- the copy ------------------------------------------------------------------------------


def tracked_files(root: Path) -> list[Path]:
    out = subprocess.run(["git", "ls-files", "-z"], cwd=root, capture_output=True, check=True).stdout
    return [Path(p) for p in out.decode().split("\0") if p]


def make_copy(dest: Path) -> None:
    """The tracked files as they are on disk (uncommitted edits included), plus the numba
    cache of the reference solver (so that unmutated kernels need not compile again)."""
    for rel in tracked_files(ROOT):
        src = ROOT / rel
        if not src.exists():  # deleted in the working tree
            continue
        (dest / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dest / rel)
    cache = ROOT / "reference_solver" / "__pycache__"
    if cache.is_dir():
        shutil.copytree(cache, dest / "reference_solver" / "__pycache__", dirs_exist_ok=True)
    # the package maps top-level templates/ and config/ into itself (pyproject package-dir);
    # link them where the copy's package is found first, so that the copy's are read
    pkg = dest / "src" / "damper_analysis"
    for name in ("templates", "config"):
        (pkg / name).symlink_to(dest / name, target_is_directory=True)


def environment(copy: Path) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(copy / "src"), str(copy)])
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.pop("CI", None)  # a skipped engine test shows as 'skipped' in the table, not as a catch
    return env


def check_isolation(copy: Path) -> None:
    """The copy's package, templates and solver are the ones imported, not the working tree's."""
    code = (
        "import damper_analysis, reference_solver, importlib.resources as r;"
        "print(damper_analysis.__file__); print(reference_solver.__file__);"
        "print(r.files('damper_analysis.templates').joinpath('liggghts'))"
    )
    out = subprocess.run(
        [str(PYTHON), "-c", code], cwd=copy, env=environment(copy), capture_output=True, text=True, check=True
    )
    for line in out.stdout.split():
        if not Path(line).resolve().is_relative_to(copy.resolve()):
            raise SystemExit(f"isolation failed: {line} is not inside the copy {copy}")


def apply(copy: Path, mutation: Mutation) -> None:
    for rel, old, new in mutation.edits:
        path = copy / rel
        if not path.is_file():
            raise SystemExit(f"mutation {mutation.name}: {rel} does not exist any more; update the mutation")
        text = path.read_text()
        n = text.count(old)
        if n != 1:
            raise SystemExit(
                f"mutation {mutation.name}: the pattern occurs {n} times in {rel} (must be exactly once); "
                f"the code moved on, update the mutation:\n{old}"
            )
        path.write_text(text.replace(old, new))


def check_patterns(mutations: list[Mutation]) -> None:
    """Every pattern against the working tree, without running anything."""
    for mut in mutations:
        for rel, old, _ in mut.edits:
            path = ROOT / rel
            n = path.read_text().count(old) if path.is_file() else -1
            if n != 1:
                where = "missing file" if n < 0 else f"{n} matches"
                raise SystemExit(f"mutation {mut.name}: {rel}: {where}, expected exactly 1; update the mutation")


# --- running the tests ---------------------------------------------------------------------


class PytestDidNotRun(RuntimeError):
    """pytest did not start, collect or report: an error of the check, never a catch."""


def run_tests(
    copy: Path, selection: tuple[str, ...], tag: str, first_failure: bool = False
) -> tuple[list[str], list[str], int, float]:
    """(failed, skipped, passed count, seconds) of one pytest run in the copy; raises
    PytestDidNotRun when pytest exits with anything but 0 (all passed) or 1 (some failed),
    or writes no report, or selects no test."""
    report = copy / f"junit-{tag}.xml"
    log = copy / f"pytest-{tag}.log"
    cmd = [str(PYTHON), "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "no:xdist", "--tb=line",
           f"--junitxml={report}", *(["-x"] if first_failure else []), *selection]  # fmt: skip
    start = time.monotonic()
    # its own session, so that an interrupted check stops the engines it started too
    with open(log, "w") as out:
        proc = subprocess.Popen(
            cmd, cwd=copy, env=environment(copy), stdout=out, stderr=subprocess.STDOUT, start_new_session=True
        )
        try:
            proc.wait()
        except BaseException:
            os.killpg(proc.pid, signal.SIGTERM)
            raise
    seconds = time.monotonic() - start
    tail = "\n".join(log.read_text(errors="replace").splitlines()[-15:])
    if proc.returncode not in (0, 1) or not report.is_file():
        raise PytestDidNotRun(f"pytest {' '.join(selection)}: exit {proc.returncode}, no verdict:\n{tail}")
    failed, skipped, passed = [], [], 0
    for case in ET.parse(report).getroot().iter("testcase"):
        name = f"{Path(case.get('file') or case.get('classname', '').replace('.', '/')).stem}::{case.get('name')}"
        if case.find("failure") is not None or case.find("error") is not None:
            failed.append(name)
        elif case.find("skipped") is not None:
            skipped.append(name)
        else:
            passed += 1
    if not (failed or skipped or passed):
        raise PytestDidNotRun(f"pytest {' '.join(selection)} selected no test:\n{tail}")
    return failed, skipped, passed, seconds


def run_mutation(mut: Mutation, workdir: Path, first_failure: bool = False) -> dict:
    """Every selection of the mutation on its mutated copy: {selection: failed tests}."""
    copy = workdir / mut.name
    copy.mkdir()
    make_copy(copy)
    check_isolation(copy)
    apply(copy, mut)
    caught: dict[str, list[str]] = {}
    skipped: list[str] = []
    passed, seconds = 0, 0.0
    try:
        for i, selection in enumerate(mut.tests):
            f, s, p, t = run_tests(copy, selection, f"{i}", first_failure)
            caught[" ".join(selection)] = f
            skipped += s
            passed += p
            seconds += t
    finally:
        shutil.rmtree(copy, ignore_errors=True)
    failed = sorted({name for names in caught.values() for name in names})
    return {"mutation": mut, "caught": caught, "failed": failed, "skipped": skipped, "passed": passed,
            "seconds": seconds}  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="only check that every pattern matches exactly once")
    ap.add_argument("--only", nargs="+", metavar="NAME", help="run these mutations only")
    ap.add_argument("--layer", choices=["engine", "analysis"], help="run the mutations of one layer only")
    ap.add_argument("--first-failure", action="store_true", help="stop each mutated selection at its first failure")
    ap.add_argument("--without", nargs="+", default=[], metavar="PATH", help="leave out the selections naming PATH")
    args = ap.parse_args(argv)

    mutations = MUTATIONS
    if args.only:
        unknown = set(args.only) - {m.name for m in MUTATIONS}
        if unknown:
            raise SystemExit(f"unknown mutations {sorted(unknown)}; known: {[m.name for m in MUTATIONS]}")
        mutations = [m for m in MUTATIONS if m.name in args.only]
    if args.layer:
        mutations = [m for m in mutations if m.layer == args.layer]
    if args.without:
        mutations = [replace(m, tests=tuple(t for t in m.tests if not set(t) & set(args.without))) for m in mutations]
        empty = [m.name for m in mutations if not m.tests]
        if empty:
            raise SystemExit(f"--without {' '.join(args.without)} leaves no selection for {', '.join(empty)}")
    check_patterns(mutations)
    print(f"{len(mutations)} mutations, every pattern matches exactly once in {ROOT}")
    if args.check:
        return 0

    with tempfile.TemporaryDirectory(prefix="mutations-") as tmp:
        workdir = Path(tmp)
        try:
            # the unmutated copy must pass every selection the mutations use
            selections = tuple(dict.fromkeys(t for m in mutations for t in m.tests))
            clean = run_mutation(Mutation("baseline", "no mutation", (), selections), workdir)
            print(f"baseline: {clean['passed']} passed, {len(clean['failed'])} failed in {clean['seconds']:.0f} s")
            if clean["failed"]:
                print("the unmutated tree fails: " + ", ".join(clean["failed"]))
                return 1
            rows = []
            for mut in mutations:
                res = run_mutation(mut, workdir, args.first_failure)
                rows.append(res)
                status = "CAUGHT" if res["failed"] else "MISSED"
                print(f"{status:6s} {mut.name} ({res['seconds']:.0f} s): {', '.join(res['failed']) or '-'}", flush=True)
        except PytestDidNotRun as err:
            print(f"ERROR: {err}")
            return 2

    print("\n| mutation | what | selection | tests that failed |\n|---|---|---|---|")
    for r in rows:
        mut = r["mutation"]
        for i, (selection, failed) in enumerate(r["caught"].items()):
            head = f"`{mut.name}` | {mut.what}" if i == 0 else " | "
            print(f"| {head} | `{selection}` | {'<br>'.join(failed) if failed else 'none'} |")
    missed = [r["mutation"].name for r in rows if not r["failed"]]
    if missed:
        print(f"\nNOT CAUGHT: {', '.join(missed)}")
        return 1
    print(f"\nall {len(rows)} mutations caught")
    return 0


if __name__ == "__main__":
    sys.exit(main())
