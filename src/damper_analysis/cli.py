"""The `damper` command line: check, render, run, metrics, compare, engines.

Every expected failure ends in one line on stderr, `damper: <what is wrong>`, and an exit
code (README "Exit codes"); a traceback is shown only with `--debug`. With `--json`,
stdout holds only the data (one JSON document) and everything else goes to stderr.
Nothing is written before every input (scene, --set, options, output folder) is checked.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
import time
import traceback
from collections.abc import Callable
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING, Any, NoReturn, TypeVar

from damper_analysis import __version__

if TYPE_CHECKING:
    from damper_analysis.engines.base import Option
    from damper_analysis.model.scene import Scene
    from damper_analysis.results.metrics import Metrics
    from damper_analysis.results.trace import Trace

# Exit codes (documented in the README).
OK = 0
INTERNAL = 1  # a bug: rerun with --debug for the traceback
BAD_INPUT = 2  # scene, --set, options or paths refused (argparse uses 2 for usage errors too)
ENGINE_FAILED = 3  # the engine failed, blew up or is not installed; its log is named
BAD_RUN = 4  # metrics/compare: not a finished, consistent run directory
TIMED_OUT = 5  # the engine ran longer than --timeout and was stopped
BROKEN_PIPE = 128 + signal.SIGPIPE  # stdout closed early (`damper check ... | head -2`)
# interrupted by a signal: 128 + its number (SIGINT 130, SIGTERM 143, SIGHUP 129)

N = TypeVar("N", int, float)  # a number read from the command line


class UsageError(ValueError):
    """A command-line value that cannot be used (exit BAD_INPUT)."""


def _one_line(err: BaseException) -> str:
    lines = [ln.strip() for ln in str(err).splitlines() if ln.strip()]
    if len(lines) > 1 and lines[0].endswith(":"):
        return lines[0] + " " + "; ".join(lines[1:])
    return "; ".join(lines) or type(err).__name__


def _say(*parts: object) -> None:
    """Prose for the user: stderr, so that stdout holds only the data."""
    print(*parts, file=sys.stderr)


# --- argument checks ---------------------------------------------------------------------


def _overrides(pairs: list[str] | None) -> dict:
    """`--set particles.count=30` pairs as a dotted-key mapping; values parsed as YAML
    (strictly: a repeated key is an error). The mapping is applied by the one override
    function (load_scene -> model.overrides.override: dotted keys, list indices such as
    particles.groups.0.count=5)."""
    from damper_analysis.model.yamlio import YamlError, parse_yaml

    out = {}
    for item in pairs or []:
        key, eq, value = item.partition("=")
        key = key.strip()
        if not eq or not key or any(not part for part in key.split(".")):
            raise UsageError(f"--set {item!r}: expected KEY=VALUE with a dotted key, e.g. particles.count=30")
        try:
            out[key] = parse_yaml(value, f"--set {key}")
        except YamlError as err:
            raise UsageError(str(err)) from None
    return out


def _checked_value(parse: Callable[[str], N], kind: str, ok: Callable[[N], bool], allowed: str) -> Callable[[str], N]:
    """An argparse `type`: the text parsed, refused unless it is `kind` and `ok` holds
    (the message names the text and what is allowed)."""

    def value_of(text: str) -> N:
        try:
            value = parse(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {kind}") from None
        if not ok(value):
            raise argparse.ArgumentTypeError(f"{text} must be {allowed}")
        return value

    return value_of


_threshold = _checked_value(
    float, "a number", lambda v: math.isfinite(v) and 0 < v < 1, "a fraction of the initial amplitude in (0, 1)"
)
_nonnegative_int = _checked_value(int, "an integer", lambda v: v >= 0, ">= 0")


def _output_folder(path: str, args: argparse.Namespace | None = None) -> Path:
    """The output folder, refused before anything is written if it is a file, lies in a
    file, cannot be written, or is not one a run of `args.engine` may use (engines/rundir.py:
    files the package did not write, without --force; an input where the run writes)."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--output {path}: is a file, not a folder")
    existing = out
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise UsageError(f"--output {path}: {existing} is a file, so the folder cannot be made")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise UsageError(f"--output {path}: {existing} is not writable")
    if args is not None:
        from damper_analysis.engines import get_engine, known_outputs

        get_engine(args.engine).folder(out, force=args.force).check(_inputs(args), known_outputs())
    return out


def _declared_options() -> dict[str, tuple[Option, list[str]]]:
    """Every run option any engine declares (Engine.options), by name, with the engines
    that take it, in engines.ENGINES order."""
    from damper_analysis.engines import ENGINES, get_engine

    out: dict[str, tuple[Option, list[str]]] = {}
    for name in ENGINES:
        engine = get_engine(name)
        for option in engine.options:
            out.setdefault(option.name, (option, []))[1].append(engine.capabilities.label)
    return out


def _option_value(option: Option) -> Callable[[str], Any]:
    """The argparse `type` of a number option: its kind, within its declared bounds."""
    unit = " of seconds" if option.unit == "s" else ""
    kind = "an integer" if option.kind is int else f"a number{unit}"
    if option.above is not None:
        return _checked_value(
            option.kind,
            kind,
            lambda v: math.isfinite(v) and v > option.above,
            f"{kind} > {option.above:g}",
        )
    if option.minimum is not None:
        return _checked_value(
            option.kind, kind, lambda v: math.isfinite(v) and v >= option.minimum, f">= {option.minimum:g}"
        )
    return _checked_value(option.kind, kind, math.isfinite, "finite")


def _engine_flags(sp: argparse.ArgumentParser, stages: tuple[str, ...]) -> None:
    """A flag for every declared run option of these stages (Option.stage): `--name`, its
    help naming the engines that take it; a bool option whose value another option is
    (Option.value_of) takes it as its optional argument (`--dump [EVERY]`)."""
    declared = _declared_options()
    for name, (option, takers) in declared.items():
        if option.value_of is not None or option.stage not in stages:
            continue
        flag, who = "--" + name.replace("_", "-"), ", ".join(takers)
        partner = next((o for o, _ in declared.values() if o.value_of == name), None)
        if option.kind is bool and partner is not None:
            sp.add_argument(
                flag,
                nargs="?",
                const=True,
                type=_option_value(partner),
                metavar="EVERY",
                help=f"{who}: {option.help}; EVERY: {partner.help}",
            )
        elif option.kind is bool:
            sp.add_argument(flag, action="store_true", help=f"{who}: {option.help}")
        else:
            metavar = "S" if option.unit == "s" else ("N" if option.kind is int else "X")
            sp.add_argument(flag, type=_option_value(option), metavar=metavar, help=f"{who}: {option.help}")


def _inputs(args: argparse.Namespace) -> tuple[str, ...]:
    """The input files of a run or render: never overwritten or cleared by it."""
    return tuple(p for p in (args.scene, getattr(args, "materials", None)) if p)


def _engine_options(args: argparse.Namespace) -> dict:
    """The engine options the command line asks for (checked against the engine later):
    every declared option given, none that the engine has natively (max_overlap on an
    engine whose traces always hold the column)."""
    from damper_analysis.engines import get_engine

    native = get_engine(args.engine).capabilities.native_overlap
    options: dict[str, Any] = {}
    for name, (option, _) in _declared_options().items():
        value = getattr(args, name, None)
        if option.value_of is not None or value is None or value is False:
            continue
        if name == "max_overlap" and native:
            continue
        partner = next((o for o, _ in _declared_options().values() if o.value_of == name), None)
        if partner is not None:
            options[name] = True
            if value is not True:
                options[partner.name] = value
        else:
            options[name] = value
    return options


def _load(args: argparse.Namespace) -> Scene:
    from damper_analysis.model.scene import load_scene

    materials = getattr(args, "materials", None)
    if materials is not None and not Path(materials).is_file():
        raise UsageError(f"--materials {materials}: no such file")
    return load_scene(args.scene, _overrides(args.set), materials=materials)


# --- commands ----------------------------------------------------------------------------


class ProgressBar:
    """A one-line progress indicator on stderr, for long runs."""

    def __init__(self, label: str, enabled: bool = True):
        self.label, self.enabled, self.start, self.last = label, enabled and sys.stderr.isatty(), time.time(), -1

    def __call__(self, fraction: float) -> None:
        pct = int(100 * fraction)
        if not self.enabled or pct == self.last:
            return
        self.last = pct
        elapsed = time.time() - self.start
        eta = elapsed * (1 - fraction) / fraction if fraction > 0 else math.nan
        sys.stderr.write(f"\r{self.label}: {pct:3d} %  elapsed {elapsed:6.1f} s  left {eta:6.1f} s")
        sys.stderr.flush()
        if pct >= 100:
            sys.stderr.write("\n")


def _fmt(value: object) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _strict_json(value: object) -> object:
    """`value` with every non-finite float as null: JSON has no NaN or Infinity, and strict
    parsers (jq, JSON.parse) refuse Python's bare `NaN`."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _strict_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_strict_json(v) for v in value]
    return value


def _print_json(data: object) -> None:
    print(json.dumps(_strict_json(data), indent=2, sort_keys=True, default=str, allow_nan=False))


def cmd_check(args: argparse.Namespace) -> int:
    from damper_analysis.studies.validation import memory_estimate_mb, validate

    scene = _load(args)
    d = validate(scene, args.engine)
    memory = memory_estimate_mb(scene, args.engine)
    if args.json:
        _print_json(
            {"scene": scene.name, "scene_hash": scene.digest(), "valid": True, "memory_mb": memory, **d.as_dict()}
        )
        return OK
    print(f"scene {scene.name} ({scene.digest()}): valid")
    for key, value in [*d.as_dict().items(), ("memory_mb", memory)]:
        print(f"  {key:26s} {_fmt(value)}")
    return OK


def cmd_render(args: argparse.Namespace) -> int:
    from damper_analysis.engines import get_engine, known_outputs
    from damper_analysis.studies.validation import validate

    scene = _load(args)
    options = _engine_options(args)
    validate(scene, args.engine, options)
    out = _output_folder(args.output, args)
    path = get_engine(args.engine).render(
        scene, out, force=args.force, inputs=_inputs(args), known=known_outputs(), **options
    )
    print(path)
    return OK


def cmd_run(args: argparse.Namespace) -> int:
    if args.seeds is not None:
        return _run_seeds(args)
    from damper_analysis.runner import run_scene
    from damper_analysis.studies.validation import validate

    scene = _load(args)
    options = _engine_options(args)
    validate(scene, args.engine, options)
    out = _output_folder(args.output, args)
    bar = ProgressBar(f"{scene.name} on {args.engine}", not args.quiet)
    _, m = run_scene(scene, args.engine, out, progress=bar, force=args.force, inputs=_inputs(args), **options)
    if args.json:
        _print_json(m)
    else:
        _print_metrics(m)
    return OK


def _run_seeds(args: argparse.Namespace) -> int:
    """`damper run --seeds S1 S2 ...`: the seeds of the case in this process (the start-up
    paid once), one ordinary run folder a seed (--output with {seed} in it), each as
    `damper run --set particles.seed=S` writes it. Every scene and folder is checked before
    the first run; a failed run keeps its log and the others go on; the exit code is the
    first failure's."""
    from damper_analysis.runner import run_batch, seed_runs
    from damper_analysis.studies.validation import validate

    materials = getattr(args, "materials", None)
    if materials is not None and not Path(materials).is_file():
        raise UsageError(f"--materials {materials}: no such file")
    if len(args.seeds) > 1 and "{seed}" not in args.output:
        raise UsageError(f"--output {args.output}: must hold {{seed}} with several --seeds (one folder a seed)")
    runs = seed_runs(args.scene, args.seeds, args.output, _overrides(args.set), materials=materials)
    options = _engine_options(args)
    for run in runs:
        validate(run.scene, args.engine, options)
        _output_folder(str(run.outdir), args)
    quiet = args.quiet
    run_batch(
        runs,
        args.engine,
        progress=lambda run: ProgressBar(
            f"{run.scene.name} seed {run.scene.particles.seed} on {args.engine}", not quiet
        ),
        force=args.force,
        inputs=_inputs(args),
        **options,
    )
    finished = {r.scene.particles.seed: (r.outdir, r.metrics) for r in runs if r.metrics is not None}
    if args.json:
        _print_json({str(seed): m for seed, (_, m) in finished.items()})
    else:
        for seed, (outdir, m) in finished.items():
            print(f"seed {seed} ({outdir}):")
            _print_metrics(m)
    failed = [(r.scene.particles.seed, r.error) for r in runs if r.error is not None]
    for seed, err in failed:
        print(f"damper: seed {seed}: {_one_line(err)}", file=sys.stderr)
    if failed:
        raise failed[0][1]
    return OK


def _with_unit(value: object, name: str) -> str:
    """A metric's value and, for a finite number, its unit (results/metrics.py Metrics)."""
    from damper_analysis.results.metrics import unit

    u = unit(name)
    number = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    return _fmt(value) + (f" {u}" if number and u not in ("", "1") else "")


def _print_metrics(m: Metrics) -> None:
    """The record's brief metrics (Quantity.brief), each with its unit, then the
    dissipation by mechanism and what a driven run adds."""
    from damper_analysis.results.metrics import QUANTITIES

    for k, q in QUANTITIES.items():
        if q.brief and k in m:
            print(f"  {k:22s} {_with_unit(m.get(k), k)}")
    for k, v in m.get("dissipation", {}).items():
        print(f"  dissipated {k:11s} {_with_unit(v, 'dissipation')}")
    for k in ("energy_per_cycle", "loss_factor"):
        if k in m:
            print(f"  {k:22s} {_with_unit(m.get(k), k)}  (from the dissipation tallies)")
    for k, v in (m.get("forced") or {}).items():  # harmonic drive: the fill's F_p fit (results.forced)
        print(f"  forced {k:15s} {_fmt(v)}")


def cmd_metrics(args: argparse.Namespace) -> int:
    from damper_analysis.engines.rundir import MANIFEST, RunDirectory
    from damper_analysis.model.scene import load_scene
    from damper_analysis.results.metrics import METRICS_FILE, compute_metrics, write_metrics
    from damper_analysis.results.trace import read_trace, recorded_scene
    from damper_analysis.runner import case_metrics

    if getattr(args, "plot", None):
        _plot_path(args.plot)
    run = Path(args.run)
    trace = read_trace(run)  # refuses a trace that does not match its sidecar or scene
    scene_file = recorded_scene(run)
    if scene_file is not None:
        m = case_metrics(load_scene(scene_file), trace, args.threshold)
    else:
        m = compute_metrics(trace, args.threshold)
    write_metrics(run, m)
    if (run / MANIFEST).is_file():  # a run folder of the package's: it lists what it holds
        RunDirectory(run, ()).record(METRICS_FILE)
    if getattr(args, "measured", None):
        return _measured_beside(args, trace, m)
    if args.json:
        _print_json(m)
    else:
        _print_metrics(m)
    return OK


# the metrics of a run and of a rig trace side by side (names of results/metrics.py Metrics)
MEASURED_KEYS = ("decay_time", "crossing_time", "fit_decay_time", "period", "initial_amplitude")


def _plot_path(path: str) -> str:
    """--plot FILE, refused before any work if matplotlib cannot write its format."""
    from matplotlib.figure import Figure

    formats = Figure().canvas.get_supported_filetypes()
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in formats:
        raise UsageError(
            f"--plot {path}: {'.' + suffix if suffix else 'no suffix'} is not a format matplotlib writes; "
            f"allowed: {', '.join('.' + f for f in sorted(formats))}"
        )
    parent = Path(path).parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise UsageError(f"--plot {path}: {parent} is not a writable folder")
    return path


def _measured_beside(args: argparse.Namespace, trace: Trace, m: Metrics) -> int:
    """--measured FILE: the same metrics of a rig trace, beside the run's; --plot PNG
    overlays both on the run's decay plot."""
    from damper_analysis.results.measured import MeasuredError, read_measured
    from damper_analysis.results.metrics import compute_metrics

    try:
        measured = read_measured(args.measured)
    except MeasuredError as err:
        raise UsageError(str(err)) from None
    mm = compute_metrics(measured.trace(), args.threshold, measure=m.get("decay_measure"))
    if args.plot:
        from damper_analysis.studies.figures.measured import measured_plot

        measured_plot(trace.table, measured.trace().table, f"{args.run} vs {args.measured}", args.plot)
        _say(f"plot: {args.plot}")
    if args.json:
        _print_json({"run": m, "measured": {**mm, "quantity": measured.quantity}})
        return OK
    print(f"{'':20s} {'run':>12s} {'measured':>12s}")
    for key in MEASURED_KEYS:
        a, b = m.get(key), mm.get(key)
        print(f"{key:20s} {a if a is not None else float('nan'):12.5g} {b if b is not None else float('nan'):12.5g}")
    return OK


def _param(text: str) -> dict:
    """--param KEY=LO:HI (KEY may be several keys joined by ',' that take one value)."""
    key, sep, rng = text.partition("=")
    lo, sep2, hi = rng.partition(":")
    try:
        low, high = float(lo), float(hi)
    except ValueError:
        low = high = math.nan
    if not (sep and sep2 and key and math.isfinite(low) and math.isfinite(high) and low < high):
        raise argparse.ArgumentTypeError(f"{text!r}: give KEY=LOW:HIGH with finite numbers, LOW < HIGH")
    keys = key.split(",")
    return {"key": keys if len(keys) > 1 else keys[0], "name": key, "bounds": [low, high]}


def cmd_calibrate(args: argparse.Namespace) -> int:
    """Several unknowns from measured traces (or a calibration file): the posterior summary,
    the predictive of every trace, the tables and figures in --output."""
    from damper_analysis.studies.calibration_spec import SpecError, load_calibration, spec_from_dict
    from damper_analysis.studies.joint_calibration import calibrate_jointly, problem_from_spec, write_figures

    out = Path(args.output)
    try:
        if args.spec:
            if args.scene or args.measured or args.param:
                raise UsageError(
                    "--spec FILE takes the scene, traces and parameters from the file: give no SCENE, --measured or --param"
                )
            spec_path = Path(args.spec)
            spec = load_calibration(spec_path)
        else:
            if not (args.scene and args.measured and args.param):
                raise UsageError("give SCENE, at least one --measured TRACE and one --param KEY=LO:HI (or --spec FILE)")
            spec_path = Path.cwd() / "command-line"
            traces = [
                {
                    "name": f"measured{i + 1}",
                    "scene": str(Path(args.scene).resolve()),
                    "measured": str(Path(m).resolve()),
                    "overrides": _overrides(args.set),
                    "features": args.feature or DEFAULT_FEATURES,
                }
                for i, m in enumerate(args.measured)
            ] + [
                {
                    "name": f"predict{i + 1}",
                    "scene": str(Path(args.scene).resolve()),
                    "measured": str(Path(m).resolve()),
                    "overrides": _overrides(args.set),
                    "features": args.feature or DEFAULT_FEATURES,
                    "predict_only": True,
                }
                for i, m in enumerate(args.predict or [])
            ]
            spec = spec_from_dict(
                {
                    "name": "cli",
                    "parameters": args.param,
                    "targets": {"traces": traces},
                    "method": {
                        "engine": args.engine,
                        "seeds": args.seeds,
                        "design": {"points": args.points, "seed": 0},
                        "refinement": {"rounds": args.rounds, "points": 3},
                        "mcmc": {"steps": args.steps, "burn": args.steps // 4},
                        "screening": {"trajectories": args.screen} if args.screen else None,
                        "budget_runs": args.budget,
                        "loo": False,
                        "level": args.level,
                    },
                },
                "from the command line",
            )
        model = args.model or next(iter(spec.models))
        if model not in spec.models:
            raise UsageError(f"--model {model!r}: the file has {', '.join(spec.models)}")
        from damper_analysis.results.measured import MeasuredError

        try:
            problem = problem_from_spec(spec, spec_path, model, out, log=_say)
        except MeasuredError as err:
            raise UsageError(str(err)) from None
    except SpecError as err:
        raise UsageError(str(err)) from None
    result = calibrate_jointly(problem, out, log=_say)
    figures = write_figures(result, out)
    report = {
        c.column: {"summary": c.summary, "predictive": c.predictive, "loo": c.loo, "converged": c.posterior.converged}
        for c in result.columns
    }
    if args.json:
        _print_json({"columns": report, "figures": [str(f) for f in figures], "output": str(out)})
        return OK
    for c in result.columns:
        print(
            f"posterior ({c.column}; {c.posterior.draws.shape[0]} draws, "
            + ("converged)" if c.posterior.converged else "NOT converged: more --steps)")
        )
        for r in c.summary:
            if "low" in r:
                print(f"  {r['unknown']:32s} {r['median']:10.4g}  {r['interval']} [{r['low']:.4g}, {r['high']:.4g}]")
            else:
                print(f"  {r['unknown']:32s} {r['median']:10.4g}  {r['interval']}")
        print("posterior predictive of each target:")
        for r in c.predictive:
            inside = "" if r["inside"] is None else ("inside" if r["inside"] else "OUTSIDE")
            print(
                f"  {r['target']:32s} {r['role']:9s} observed {r['observed']:.4g}, {r['interval']} "
                f"[{r['low']:.4g}, {r['high']:.4g}] {inside}"
            )
    for f in figures:
        _say(f"figure: {f}")
    _say(f"tables and run folders: {out}")
    return OK


DEFAULT_FEATURES = ["crossing@0.5", "crossing@0.2", "crossing@0.1"]


def _finished_metrics(run: str) -> Metrics:
    """The metrics of a finished run whose trace, sidecar and metrics agree."""
    from damper_analysis.results.metrics import read_metrics
    from damper_analysis.results.trace import TraceError, read_trace

    trace = read_trace(Path(run))  # refuses a table edited after the run (its checksum)
    m = read_metrics(Path(run))
    for key in ("scene_hash", "engine", "table_sha256"):
        if key == "table_sha256" and (key not in m or key not in trace.meta):  # runs before the checksum
            continue
        if m.get(key) != trace.meta.get(key):
            raise TraceError(
                f"{Path(run) / 'metrics.json'}: {key} {m.get(key)!r} is not the trace's {trace.meta.get(key)!r} "
                f"(stale metrics: run `damper metrics {run}`)"
            )
    return m


def cmd_compare(args: argparse.Namespace) -> int:
    rows = [_finished_metrics(d) for d in args.runs]
    # a difference of the reading is not one of the runs: +107 % of a trace against itself
    for key, how in (("threshold", "damper metrics RUN --threshold {}"), ("decay_measure", "decay_measure {}")):
        seen = {d: m.get(key) for d, m in zip(args.runs, rows) if m.get(key) is not None}
        if len(set(seen.values())) > 1:
            listed = ", ".join(f"{v} in {d}" for d, v in seen.items())
            raise UsageError(
                f"the runs were read with different {key} ({listed}): compare runs read alike "
                f"({how.format(next(iter(seen.values())))})"
            )
    cols = ["engine", "scene", "decay_time", "e_diss_total", "balance_residual_max", "wall_seconds"]
    ref = rows[0].get("decay_time")
    relative = [
        100 * (m["decay_time"] / ref - 1) if ref and math.isfinite(ref) and m.get("decay_time") is not None else None
        for m in rows
    ]
    if args.json:
        _print_json(
            [
                {"run": d, **{c: m.get(c) for c in cols}, "decay_time_vs_first_percent": r}
                for d, m, r in zip(args.runs, rows, relative)
            ]
        )
        return OK
    print("\t".join(["run", *cols]))
    for d, m in zip(args.runs, rows):
        print("\t".join([d] + [_fmt(m.get(c)) for c in cols]))
    for d, r in zip(args.runs[1:], relative[1:]):
        if r is not None:
            _say(f"decay time of {d} vs {args.runs[0]}: {r:+.1f} %")
    return OK


def cmd_engines(args: argparse.Namespace) -> int:
    from damper_analysis.engines import ENGINES, get_engine

    found = []
    for name in ENGINES:
        engine = get_engine(name)
        if not engine.installed():
            found.append({"engine": name, "installed": False, "version": None})
            continue
        try:
            version = engine.version()
        except Exception as err:  # an engine that cannot even report its version
            version = f"unknown ({_one_line(err)})"
        found.append({"engine": name, "installed": True, "version": version})
    if args.json:
        _print_json(found)
    else:
        for f in found:
            print(f"{f['engine']:10s} {f['version'] if f['installed'] else 'not installed'}")
    return OK


# --- the parser --------------------------------------------------------------------------


def parser() -> argparse.ArgumentParser:
    from damper_analysis.engines import ENGINES

    p = argparse.ArgumentParser(prog="damper", description="Particle-damper scenes on DEM engines (SI units).")
    p.add_argument("--version", action="version", version=f"damper_analysis {__version__}")
    p.add_argument("--debug", action="store_true", help="show the traceback of any error")
    sub = p.add_subparsers(dest="command", required=True)

    def scene_args(sp: argparse.ArgumentParser) -> None:
        sp.add_argument("scene", help="scene YAML file")
        sp.add_argument(
            "--set",
            action="append",
            metavar="KEY=VALUE",
            help="override a scene value, dotted key (repeatable), e.g. particles.count=30",
        )
        sp.add_argument(
            "--materials",
            metavar="FILE",
            help="material library for materials given by name (default: the scene's material_library, "
            "else the package's config/materials.yaml)",
        )

    def json_arg(sp: argparse.ArgumentParser) -> None:
        sp.add_argument("--json", action="store_true", help="print the data as JSON on stdout (prose to stderr)")

    sp = sub.add_parser("check", help="validate a scene and print its derived numbers")
    scene_args(sp)
    sp.add_argument("--engine", "-e", choices=list(ENGINES), help="also check the memory estimate for this engine")
    json_arg(sp)
    sp.set_defaults(func=cmd_check)
    for name, func, helptext in (
        ("render", cmd_render, "write an engine's input files"),
        ("run", cmd_run, "render, run, parse and compute metrics"),
    ):
        sp = sub.add_parser(name, help=helptext)
        scene_args(sp)
        sp.add_argument("--engine", "-e", required=True, choices=list(ENGINES))
        sp.add_argument("--output", "-o", required=True, help="run directory")
        # the engines' run options (Engine.options): those that change the inputs on both,
        # those that only change how the engine runs on `run`
        _engine_flags(sp, ("input", "run") if name == "run" else ("input",))
        sp.add_argument(
            "--force",
            action="store_true",
            help="use an output folder that holds files damper did not write (they are kept, never overwritten)",
        )
        if name == "run":
            sp.add_argument("--quiet", "-q", action="store_true", help="no progress line")
            sp.add_argument(
                "--seeds",
                type=_nonnegative_int,
                nargs="+",
                metavar="SEED",
                help="run the case once per packing seed in this one process (--output with {seed} in it, "
                "one ordinary run folder a seed, as --set particles.seed=SEED writes it)",
            )
            json_arg(sp)
        sp.set_defaults(func=func)
    sp = sub.add_parser("metrics", help="(re)compute the metrics of a finished run")
    sp.add_argument("run", help="run directory with trace.csv and trace.json")
    sp.add_argument(
        "--threshold", type=_threshold, default=None, help="decay threshold, fraction of the initial amplitude"
    )
    sp.add_argument(
        "--measured",
        metavar="FILE",
        help="a rig trace, CSV with units in the header: 't [s]' and 'x [m]' (mm, um) or 'a [m/s^2]' (g); "
        "its metrics beside the run's",
    )
    sp.add_argument("--plot", metavar="PNG", help="with --measured: the run's decay plot with the measured trace")
    json_arg(sp)
    sp.set_defaults(func=cmd_metrics)
    sp = sub.add_parser(
        "calibrate",
        help="learn several unknowns from measured traces (or a calibration file): posterior, predictive, figures",
    )
    sp.add_argument("scene", nargs="?", help="the scene that models the rig")
    sp.add_argument(
        "--measured",
        action="append",
        metavar="TRACE",
        help="a rig trace to fit (CSV as for `damper metrics --measured`; repeatable)",
    )
    sp.add_argument("--predict", action="append", metavar="TRACE", help="a rig trace not fitted, only predicted")
    sp.add_argument(
        "--param",
        action="append",
        type=_param,
        metavar="KEY=LO:HI",
        help="an unknown: a dotted scene key (or keys joined by ',' that take one value) and its bounds (repeatable)",
    )
    sp.add_argument(
        "--feature",
        action="append",
        metavar="F",
        help="what is read from every trace: crossing@Q, fit@Q (decay to Q x the release), amplitude, phase "
        f"(a force-driven box); default {' '.join(DEFAULT_FEATURES)}",
    )
    sp.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a scene value for every run (as for `damper run`)",
    )
    sp.add_argument("--spec", metavar="FILE", help="a calibration file (config/calibration/*.yaml) instead")
    sp.add_argument("--model", help="with --spec: the model choice to calibrate (default: the first)")
    sp.add_argument("--engine", "-e", default="reference", choices=list(ENGINES))
    sp.add_argument("--seeds", type=_nonnegative_int, nargs="+", default=[1, 2], metavar="SEED")
    sp.add_argument("--points", type=int, default=8, help="Latin-hypercube design points (default 8)")
    sp.add_argument("--rounds", type=int, default=1, help="refinement rounds of 3 points (default 1)")
    sp.add_argument("--screen", type=int, default=0, metavar="R", help="Morris screening with R trajectories first")
    sp.add_argument("--steps", type=int, default=4000, help="MCMC steps per walker (default 4000)")
    sp.add_argument("--budget", type=int, default=200, help="refuse a plan of more runs (default 200)")
    sp.add_argument(
        "--level", type=_threshold, default=0.9, help="of the credible and predictive intervals (default 0.9)"
    )
    sp.add_argument("--output", "-o", required=True, help="folder of the run folders and tables (a rerun resumes)")
    json_arg(sp)
    sp.set_defaults(func=cmd_calibrate)
    sp = sub.add_parser("compare", help="compare the metrics of finished runs (the first is the reference)")
    sp.add_argument("runs", nargs="+")
    json_arg(sp)
    sp.set_defaults(func=cmd_compare)
    sp = sub.add_parser("engines", help="list the engines found and their versions")
    json_arg(sp)
    sp.set_defaults(func=cmd_engines)
    return p


# --- errors and signals ------------------------------------------------------------------


class _Signalled(KeyboardInterrupt):
    def __init__(self, signum: int):
        self.signum = signum
        super().__init__(signal.Signals(signum).name)


def _raise_signal(signum: int, frame: FrameType | None) -> NoReturn:
    raise _Signalled(signum)


def _exit_code(err: BaseException) -> tuple[int, str]:
    """(exit code, one-line message) of an error that reached the command line."""
    from damper_analysis.engines import EngineError, OptionError, RunFolderError
    from damper_analysis.engines.process import EngineInterrupted, EngineTimeout
    from damper_analysis.engines.render import RenderError
    from damper_analysis.model.scene import SceneError
    from damper_analysis.model.yamlio import YamlError
    from damper_analysis.results.trace import TraceError
    from damper_analysis.studies.tables import StudyError

    if isinstance(err, EngineInterrupted):
        return err.exit_code, _one_line(err)
    if isinstance(err, _Signalled):
        return 128 + err.signum, f"interrupted ({signal.Signals(err.signum).name})"
    if isinstance(err, KeyboardInterrupt):
        return 128 + signal.SIGINT, "interrupted (SIGINT)"
    if isinstance(err, EngineTimeout):
        return TIMED_OUT, _one_line(err)
    if isinstance(err, EngineError):
        return ENGINE_FAILED, _one_line(err)
    if isinstance(err, TraceError):
        return BAD_RUN, _one_line(err)
    if isinstance(err, (SceneError, RenderError, OptionError, UsageError, YamlError, StudyError, RunFolderError)):
        return BAD_INPUT, _one_line(err)
    if isinstance(err, OSError):  # a disk full, a folder removed under a run, ...
        from damper_analysis.model.files import disk_full

        where = f" {err.filename}" if err.filename else ""
        if disk_full(err):
            return BAD_INPUT, f"disk full: cannot write{where} ({err.strerror}); free some space and run again"
        return BAD_INPUT, f"cannot write or read{where}: {err.strerror or err}"
    return INTERNAL, f"internal error: {type(err).__name__}: {_one_line(err)} (rerun with --debug for the traceback)"


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)  # usage errors: argparse's own message, exit 2
    previous = {s: signal.signal(s, _raise_signal) for s in (signal.SIGTERM, signal.SIGHUP)}
    try:
        code = args.func(args)
        sys.stdout.flush()  # here, so that a closed pipe is caught below, not at exit
        return code
    except BrokenPipeError:
        # the reader of stdout went away (`| head`): quietly, with no further writes to it
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return BROKEN_PIPE
    except BaseException as err:
        if isinstance(err, SystemExit):
            raise
        code, message = _exit_code(err)
        if args.debug:
            traceback.print_exc()
        print(f"damper: {message}", file=sys.stderr)
        return code
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


if __name__ == "__main__":
    sys.exit(main())
