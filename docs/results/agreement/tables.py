"""The agreement ensemble's tables (config/ensembles/agreement.yaml), complete or not.

`collect` reads the finished runs of a tree that ran the ensemble (a run is finished when its
metrics.json exists), recomputes every run's metrics from its trace with this tree's code
(studies/aggregate.py `study_runs`, as the pipeline's study_metrics rule does), keeps, per
engine, the seeds that it and the reference both finished (the comparison is paired by
seed) and judges them with studies/crosscheck.py `engine_agreement` at the config's margins,
as the crosscheck rule does. An engine runs the seed plan's seeds (LIGGGHTS), or the sample
of its own stated in SAMPLES before its runs (YADE: a few cases, a few of the plan's seeds).
It writes runs.csv (the paired runs), agreement.csv and plan.csv (per case and engine: the
seeds planned, the runs finished and the pairs judged), so a case judged on fewer seeds than
its plan says so. `readme` prints the README's tables from them.

    .venv/bin/python docs/results/agreement/tables.py collect TREE docs/results/agreement/ensemble
    .venv/bin/python docs/results/agreement/tables.py readme docs/results/agreement/ensemble
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import pandas as pd
import yaml

CASES = [
    ("number", "n30"),
    ("number", "n70"),
    ("number", "n100"),
    ("material", "ceramic"),
    ("material", "lead"),
    ("material", "resin"),
    ("material", "steel"),
    ("size", "d4"),
    ("size", "d5"),
    ("size", "d8"),
]
MEASURES = [("e_diss_3periods", "energy 3 periods", "mJ", 1000.0), ("decay_time", "decay time", "s", 1.0)]
OVERLAY = "config/ensembles/agreement.yaml"
# An engine that runs a sample of its own instead of the seed plan (stated before its runs,
# from its measured cost per run: config/ensembles/agreement_yade.yaml): (study, case) -> its
# seeds, all of them seeds of the plan, so each pairs with the reference's run of that seed.
SAMPLES = {"yade": {("number", "n30"): list(range(101, 107))}}


def _merged(base: dict, over: dict) -> dict:
    """Snakemake's merge of config files: nested mappings merged, the overlay winning."""
    out = dict(base)
    for k, v in over.items():
        out[k] = _merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _cpu(tree: Path, study: str, case: str, engine: str, seeds: list[int]) -> float:
    """The mean CPU time of an engine's finished runs of a case, s: the workflow's benchmark
    files' cpu_time (psutil's, sampled: a lower bound, ~2/3 of a reference run's solver CPU
    measured alone), NaN when none has one."""
    files = [tree / f"results/benchmarks/run_case/{study}/{case}/{engine}/seed{s}.tsv" for s in seeds]
    cpu = [float(pd.read_csv(f, sep="\t")["cpu_time"].iloc[0]) for f in files if f.exists()]
    return sum(cpu) / len(cpu) if cpu else math.nan


def collect(tree: Path, out: Path, engines: list[str] | None = None) -> None:
    from damper_analysis.studies import seeds as study_seeds
    from damper_analysis.studies.aggregate import study_runs
    from damper_analysis.studies.crosscheck import engine_agreement

    cfg = _merged(*(yaml.safe_load((tree / f).read_text()) for f in ("config/config.yaml", OVERLAY)))
    plan = study_seeds.SeedPlan.from_config({**cfg["seeds"], "pilot": str(tree / cfg["seeds"]["pilot"])})
    pilot = pd.read_csv(plan.pilot)
    seeds = study_seeds.planned_seeds(plan, pilot, CASES)
    engines = list(engines or cfg["engines"])
    reference = cfg["crosscheck"]["reference"]
    cal = cfg.get("calibration", {})
    parameter = cal.get("parameter") if cal.get("enabled") else None
    runs, status = [], []
    for study, case in CASES:
        planned = {e: seeds[(study, case)] if e not in SAMPLES else SAMPLES[e].get((study, case), []) for e in engines}
        done = {
            e: [s for s in planned[e] if (tree / f"results/runs/{study}/{case}/{e}/seed{s}/metrics.json").exists()]
            for e in engines
        }
        paired = {e: [s for s in done[e] if s in done[reference]] for e in engines if e != reference}
        for e, pairs in paired.items():
            status.append(
                {
                    "study": study,
                    "case": case,
                    "engine": e,
                    "planned": len(planned[e]),
                    "done_reference": len(done[reference]),
                    "done_engine": len(done[e]),
                    "pairs": len(pairs),
                    "complete": len(pairs) == len(planned[e]) > 0,
                    "cpu_s_reference": _cpu(tree, study, case, reference, done[reference]),
                    "cpu_s_engine": _cpu(tree, study, case, e, done[e]),
                }
            )
        ref_seeds = sorted({s for pairs in paired.values() for s in pairs})
        keys = [(case, reference, s) for s in ref_seeds] + [(case, e, s) for e, pairs in paired.items() for s in pairs]
        if not keys:
            continue
        table, _ = study_runs(
            study,
            keys,
            run_dirs=[str(tree / f"results/runs/{study}/{c}/{e}/seed{s}") for c, e, s in keys],
            scene_files=[str(tree / f"results/scenes/{study}/{c}/seed{s}.yaml") for c, e, s in keys],
            threshold=cfg["metrics"]["threshold"],
            parameter=parameter,
            measure=cfg["metrics"].get("measure"),
        )
        runs.append(table)
    out.mkdir(parents=True, exist_ok=True)
    all_runs = pd.concat(runs, ignore_index=True)
    all_runs.to_csv(out / "runs.csv", index=False)
    margins = {m: v["relative"] for m, v in cfg["crosscheck"]["margins"].items()}
    engine_agreement(all_runs, reference, margins, known=cfg["crosscheck"].get("known_differences", {})).to_csv(
        out / "agreement.csv", index=False
    )
    pd.DataFrame(status).to_csv(out / "plan.csv", index=False)


def table(agreement: pd.DataFrame, runs: pd.DataFrame, plan: pd.DataFrame, engines: list[str]) -> str:
    """One row per case and measure that one of `engines` runs: the reference's mean, each
    engine's difference as its interval (its kind and n in the cell), its verdict and the
    pairs judged of those planned."""
    head = ["case", "measure", "reference mean (sd), n"]
    for e in engines:
        head += [
            f"{e} - reference (90 % interval, kind and n)",
            f"{e} verdict (seeds to settle)",
            f"{e} pairs / planned",
        ]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for study, case in CASES:
        mine = plan[(plan["study"] == study) & (plan["case"] == case) & plan["engine"].isin(engines)]
        if not (mine["planned"] > 0).any():
            continue  # a case none of these engines runs
        for measure, label, unit, scale in MEASURES:
            ref = runs[(runs["study"] == study) & (runs["case"] == case) & (runs["engine"] == "reference")][measure]
            cells = [f"{study} {case}", label]
            cells.append(
                f"{scale * ref.mean():.3f} {unit} (sd {scale * ref.std():.3f}), n = {len(ref)}"
                if len(ref)
                else "no pair finished"
            )
            for e in engines:
                sel_p = plan[(plan["study"] == study) & (plan["case"] == case) & (plan["engine"] == e)]
                if sel_p.empty or sel_p.iloc[0]["planned"] == 0:
                    cells += ["", "not run", "0 / 0"]
                    continue
                p = sel_p.iloc[0]
                sel = agreement[
                    (agreement["study"] == study)
                    & (agreement["case"] == case)
                    & (agreement["engine"] == e)
                    & (agreement["measure"] == measure)
                ]
                if sel.empty:
                    cells += ["", "not judged", f"{p['pairs']} / {p['planned']} (partial)"]
                    continue
                r = sel.iloc[0]
                cells.append(str(r["interval"]) if isinstance(r["interval"], str) else str(r["note"]))
                v = str(r["verdict"])
                if v == "inconclusive" and math.isfinite(r["seeds_to_settle"]):
                    v = f"inconclusive ({int(r['seeds_to_settle'])})"
                if not p["complete"]:
                    # a look before the plan's last seed is not the planned test (its error
                    # rate is not the test's): said as what it is, never counted as a verdict
                    v = f"interim, {p['pairs']} of {p['planned']} pairs: {v}"
                cells.append(f"**{v}**" if p["complete"] and r["verdict"] in ("agrees", "differs") else v)
                cells.append(f"{p['pairs']} / {p['planned']}" + ("" if p["complete"] else " (partial)"))
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def counts(agreement: pd.DataFrame, plan: pd.DataFrame) -> str:
    """Verdicts per engine and measure over the cases that ran their whole plan; the others
    listed with their pairs done of planned (not verdicts)."""
    lines = [
        "| engine | measure | cases run on their whole plan | agrees | differs | inconclusive | not yet judged (pairs done / planned) | not run |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for (engine, measure), g in agreement.groupby(["engine", "measure"], sort=False):
        ep = plan[plan["engine"] == engine]
        complete = {(r.study, r.case) for r in ep.itertuples() if r.complete}
        short = [f"{r.case} {r.pairs}/{r.planned}" for r in ep.itertuples() if r.planned and not r.complete]
        unrun = [r.case for r in ep.itertuples() if not r.planned]
        g = g[[(s, c) in complete for s, c in zip(g["study"], g["case"])]]
        v = g["verdict"].value_counts()
        lines.append(
            f"| {engine} | {measure} | {len(g)} of {len(CASES)} | {v.get('agrees', 0)} | {v.get('differs', 0)} "
            f"| {v.get('inconclusive', 0)} | {', '.join(short) or 'none'} | {', '.join(unrun) or 'none'} |"
        )
    return "\n".join(lines)


def _more(n: float, done: int, per_pair: float, n_max: int) -> str:
    """CPU-h of the pairs beyond `done` that n asks for."""
    return "out of reach" if n > n_max else f"{max(0, n - done) * per_pair:.2f}"


def need(agreement: pd.DataFrame, runs: pd.DataFrame, plan: pd.DataFrame) -> str:
    """Every comparison left inconclusive on its whole plan: the spread of its per-seed
    difference, the pairs that settle it (at the measured difference taken as the true one,
    as `seeds_to_settle`; and if the true difference were 0, as the plan assumed) and the CPU
    the pairs beyond those run would take at the measured cost per pair (reference + engine,
    the benchmarks' cpu_time: a lower bound)."""
    from damper_analysis.results import statistics as st
    from damper_analysis.studies.crosscheck import ALPHA, N_MAX, POWER

    lines = [
        "| engine | case | measure | pairs run | difference, spread per seed | pairs to settle (at the measured difference) | more CPU-h | pairs to settle (if the true difference were 0) | more CPU-h |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in agreement.itertuples():
        p = plan[(plan["study"] == r.study) & (plan["case"] == r.case) & (plan["engine"] == r.engine)].iloc[0]
        if not p["complete"] or r.verdict != "inconclusive":
            continue
        side = runs[(runs["study"] == r.study) & (runs["case"] == r.case)].pivot_table(
            index="seed", columns="engine", values=r.measure
        )
        pair = side[[r.engine, "reference"]].dropna()
        sd = float((pair[r.engine] - pair["reference"]).std() / pair["reference"].mean())
        at_zero = st.seeds_for_equivalence(sd, r.margin, 0.0, ALPHA, POWER, N_MAX)
        per_pair = (p["cpu_s_reference"] + p["cpu_s_engine"]) / 3600

        lines.append(
            f"| {r.engine} | {r.case} | {r.measure} | {len(pair)} | {100 * r.relative_difference:+.2f} %, "
            f"{100 * sd:.2f} % | {int(r.seeds_to_settle)} | {_more(r.seeds_to_settle, len(pair), per_pair, N_MAX)} | {at_zero} "
            f"| {_more(at_zero, len(pair), per_pair, N_MAX)} |"
        )
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)
    c = sub.add_parser("collect", help="runs.csv, agreement.csv and plan.csv from a tree's finished runs")
    c.add_argument("tree", type=Path)
    c.add_argument("out", type=Path)
    c.add_argument("--engines", nargs="+", help="engines to collect (default: the config's)")
    r = sub.add_parser("readme", help="the README's tables from a collect's output")
    r.add_argument("dir", type=Path)
    r.add_argument("--engines", nargs="+", default=["liggghts", "yade"])
    args = ap.parse_args()
    if args.command == "collect":
        collect(args.tree, args.out, args.engines)
        print(pd.read_csv(args.out / "plan.csv").to_string())
        return
    agreement, runs = pd.read_csv(args.dir / "agreement.csv"), pd.read_csv(args.dir / "runs.csv")
    plan = pd.read_csv(args.dir / "plan.csv")
    engines = [e for e in args.engines if e in set(agreement["engine"])]
    print(table(agreement, runs, plan, engines))
    print()
    print(counts(agreement, plan))
    print()
    print(need(agreement[agreement["engine"].isin(engines)], runs, plan))


if __name__ == "__main__":
    main()
