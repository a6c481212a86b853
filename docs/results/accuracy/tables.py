"""Build docs/results/accuracy/ from the runs made this session (whatever has finished):
the ensemble in ACC (one or more working directories joined by commas, each with
results/runs/{study}/{case}/{engine}/seed*/ + benchmarks) and the deterministic runs in DET
(the same; each engine and seed from the first directory that has it: one bed).
Uses the package's own analysis (the same calls as workflow/scripts/accuracy_table.py and
accuracy_deterministic.py). SPLIT (optional, a seed number): the ensemble's seeds below it
and from it on are two disjoint samples, each analysed alone; a recommendation is
established where both give it the same verdict (replication.csv)."""

import glob
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from damper_analysis.model.derived import stable_derived
from damper_analysis.model.scene import load_scene
from damper_analysis.results.trace import read_trace
from damper_analysis.studies import accuracy_pooled as P
from damper_analysis.studies.accuracy import setting_table
from damper_analysis.studies.accuracy_deterministic import DEFAULT, deterministic_tables
from damper_analysis.studies.aggregate import study_runs
from damper_analysis.studies.figures.accuracy import accuracy_figure, deterministic_figure
from damper_analysis.studies.tables import merge_tables

ACCS = [Path(a) for a in sys.argv[1].split(",")]
DETS = [Path(a) for a in sys.argv[2].split(",")]
OUT, REPO = (Path(a) for a in sys.argv[3:5])
DET_RUNS = "results/accuracy/deterministic/runs/*/*/*/*/seed*/metrics.json"
DET_RULES = ("run_accuracy_bed", "accuracy_bed_run")  # the rule's name now and before 2026-12-25
SPLIT = int(sys.argv[5]) if len(sys.argv) > 5 else None
OUT.mkdir(parents=True, exist_ok=True)
studies = merge_tables([str(REPO / "config/studies/accuracy.yaml")])
settings_of = P.settings_of(studies)
labels = {f"{s}/{c}": case.label for s, st in studies.items() for c, case in st.cases.items()}
cfg = yaml.safe_load(open(REPO / "config/config.yaml"))["accuracy"]
targets = cfg["targets"]
measures = cfg["measures"]
converged = tuple(cfg["converged"].split("/"))
default = tuple(cfg["default_case"].split("/"))
paper = tuple(cfg["paper_case"].split("/"))

# deterministic -------------------------------------------------------------------------
runs, critical, source = {}, {}, {}
found = [(DET, m) for DET in DETS for m in sorted(glob.glob(str(DET / DET_RUNS)))]
for DET, m in found:
    d = Path(m).parent
    ds, dc, engine, variant, seed = d.parts[-5], d.parts[-4], d.parts[-3], d.parts[-2], int(d.parts[-1][4:])
    if source.setdefault((engine, seed), DET) != DET:
        continue  # an engine and seed from one directory only: one bed
    scene = DET / f"results/accuracy/deterministic/scenes/{ds}/{dc}/seed{seed}.yaml"
    if scene not in critical:
        critical[scene] = stable_derived(load_scene(scene)).critical_step
    benches = [DET / f"results/benchmarks/{rule}/{ds}/{dc}/{engine}/{variant}/seed{seed}.tsv" for rule in DET_RULES]
    bench = next((b for b in benches if b.exists()), None)
    if bench is None:
        continue  # still finishing
    cpu = float(pd.read_csv(bench, sep="\t").iloc[-1]["cpu_time"])
    tr = read_trace(d)
    runs[(ds, dc, engine, variant, seed)] = (tr, float(tr.meta["dt"]) / critical[scene], cpu)
# keep each engine's seeds that have 4 stiff steps or more (a finest and 3 to fit)
scales = {k: v["stiffness_scale"] for k, v in settings_of.items()}
ok = {}
for e, s in {(k[2], k[4]) for k in runs}:
    stiff = [
        k for k in runs if k[2] == e and k[4] == s and k[3] == DEFAULT and scales.get(f"{k[0]}/{k[1]}", 1.0) == 1.0
    ]
    if len(stiff) >= 4:
        ok.update({k: v for k, v in runs.items() if k[2] == e and k[4] == s})
    else:
        print(f"deterministic: {e} seed {s} has {len(stiff)} stiff runs: left out")
orders = {}
if ok:
    table, variants, summaries, curves = deterministic_tables(
        ok, scales, cfg["deterministic"]["parting"], list(cfg["deterministic"]["times"]), cfg["default_case"]
    )
    table.to_csv(OUT / "deterministic.csv", index=False)
    with open(OUT / "deterministic.yaml", "w") as f:
        yaml.safe_dump({"summaries": summaries, "variants": variants.to_dict(orient="records")}, f, sort_keys=False)
    deterministic_figure(
        {e: table[(table["engine"] == e) & (table["seed"] == min(s))] for e, s in summaries.items()},
        curves,
        {e: s[min(s)] for e, s in summaries.items()},
        OUT / "accuracy_deterministic.png",
        labels=labels,
    )
    for engine, by_seed in summaries.items():
        ps = [s["orders"][min(s["orders"], key=float)]["box"]["p"] for s in by_seed.values() if s["orders"]]
        orders[engine] = float(np.mean(ps)) if ps else None
    print(table.to_string())
print("orders", orders)

# ensemble ------------------------------------------------------------------------------

parts = []
for study in studies:
    keys, dirs, scenes, cpu, wall = [], [], [], [], []
    found = [
        (ACC, m) for ACC in ACCS for m in sorted(glob.glob(str(ACC / f"results/runs/{study}/*/*/seed*/trace.json")))
    ]
    for ACC, m in found:
        d = Path(m).parent
        case, engine, seed = d.parts[-3], d.parts[-2], int(d.parts[-1][4:])
        if not (ACC / f"results/benchmarks/run_case/{study}/{case}/{engine}/seed{seed}.tsv").exists():
            continue  # still finishing
        if (case, engine, seed) in keys:
            continue  # the same run in two directories: the first one's
        bench = pd.read_csv(ACC / f"results/benchmarks/run_case/{study}/{case}/{engine}/seed{seed}.tsv", sep="\t").iloc[
            -1
        ]
        keys.append((case, engine, seed))
        dirs.append(str(d))
        scenes.append(str(ACC / f"results/scenes/{study}/{case}/seed{seed}.yaml"))
        cpu.append(float(bench["cpu_time"]))
        wall.append(float(bench["s"]))
    t, _ = study_runs(study, keys, dirs, scenes, threshold=None)
    t["seconds"] = t["bench_seconds"] = cpu
    t["bench_wall"] = wall
    s_ = [settings_of[f"{study}/{c}"] for c in t["case"]]
    t["fraction"] = [x["fraction"] for x in s_]
    t["stiffness_scale"] = [x["stiffness_scale"] for x in s_]
    parts.append(t)
runs_df = pd.concat(parts, ignore_index=True)
runs_df.to_csv(OUT / "runs.csv", index=False)
settings, recs, fits = P.study_tables(runs_df, converged, orders, targets, measures)
settings.insert(3, "label", [labels[f"{s}/{c}"] for s, c in zip(settings["study"], settings["case"])])
settings.to_csv(OUT / "settings.csv", index=False)
per_engine = {
    str(e): {
        "runs": len(g),
        "seeds": int(g["seed"].nunique()),
        "settings": int(g.groupby(["study", "case"]).ngroups),
        "runs_per_setting": {f"{a}/{b}": len(h) for (a, b), h in g.groupby(["study", "case"])},
        "cpu_hours": float(g["seconds"].sum() / 3600),
    }
    for e, g in runs_df.groupby("engine", sort=False)
}
rec = P.recommended_record(
    recs, settings, converged=converged, targets=targets, orders=orders, runs=per_engine, fits=fits
)
with open(OUT / "recommended.yaml", "w") as f:
    yaml.safe_dump(rec, f, sort_keys=False)
with open(OUT / "summary.md", "w") as f:
    f.write(P.summary_markdown(recs, rec["all_engines"], labels, [m for m in P.HEADLINE if m in measures]))
setting_table(runs_df, converged, reference="reference").to_csv(OUT / "table.csv", index=False)

# replication: each seed sample alone ----------------------------------------------------
if SPLIT is not None:
    samples = {
        f"seeds < {SPLIT}": runs_df[runs_df["seed"] < SPLIT],
        f"seeds >= {SPLIT}": runs_df[runs_df["seed"] >= SPLIT],
    }
    rows = []
    by_sample = {}
    for name, sruns in samples.items():
        sruns = sruns.groupby("engine").filter(lambda g: g["seed"].nunique() >= 3)
        if len(sruns):
            by_sample[name] = P.study_tables(sruns, converged, orders, targets, measures)[:2]
    both = set.intersection(*(set(st["engine"]) for st, _ in by_sample.values())) if by_sample else set()
    for r in recs.to_dict("records"):
        if not isinstance(r["setting"], str) or r["engine"] not in both:
            continue  # an engine with one sample (under 3 seeds in the other) is not replicated
        row = {k: r[k] for k in ("engine", "measure", "target", "setting", "resolved", "seconds")}
        verdicts = []
        for name, (st, sr) in by_sample.items():
            st_ = st[(st["engine"] == r["engine"]) & (st["measure"] == r["measure"])]
            hit = st_[(st_["study"] + "/" + st_["case"]) == r["setting"]]
            v = "not run" if not len(hit) else str(hit.iloc[0][f"verdict_{r['target']:g}"])
            if len(hit) and bool(hit.iloc[0]["converged"]):
                v = "holds"  # the yardstick itself
            own = sr[(sr["engine"] == r["engine"]) & (sr["measure"] == r["measure"]) & (sr["target"] == r["target"])]
            row[f"verdict ({name})"] = v
            row[f"interval ({name})"] = "-" if not len(hit) else str(hit.iloc[0]["interval"])
            row[f"runs ({name})"] = 0 if not len(hit) else int(hit.iloc[0]["runs"])
            row[f"recommended ({name})"] = (
                str(own.iloc[0]["setting"]) + ("" if bool(own.iloc[0]["resolved"]) else " (not resolved)")
                if len(own) and isinstance(own.iloc[0]["setting"], str)
                else "none"
            )
            verdicts.append(v)
        row["same verdict"] = len(verdicts) == len(samples) and len(set(verdicts)) == 1
        row["established"] = row["same verdict"] and verdicts[0] == "holds" and bool(r["resolved"])
        rows.append(row)
    replication = pd.DataFrame(rows)
    replication.to_csv(OUT / "replication.csv", index=False)
    pd.set_option("display.width", 250)
    print(replication.to_string())
kw = dict(labels=labels, targets=targets, paper_case=paper, default_case=default)
head = [m for m in measures if m in P.HEADLINE]
accuracy_figure(settings, recs, OUT / "accuracy.png", measures=head, unmeasured=["yade"], **kw)
accuracy_figure(settings, recs, OUT / "accuracy_rates.png", measures=[m for m in measures if m not in head], **kw)
pd.set_option("display.width", 250)
print(
    settings[
        ["engine", "measure", "label", "runs", "seconds", "error", "interval", "bound"]
        + [f"verdict_{t:g}" for t in targets]
    ].to_string()
)
print(yaml.safe_dump({k: rec[k] for k in ("orders", "runs", "fits", "all_engines")}, sort_keys=False))
print(open(OUT / "summary.md").read())

# markdown tables for the README ---------------------------------------------------------
md = []
for (engine, m), g in settings.groupby(["engine", "measure"], sort=False):
    md.append(f"\n#### {engine}: {P.MEASURES.get(m, m)}\n")
    md.append(
        "| setting | runs | CPU s per run (median) | error, 95 % regression t-CI (pooled, n = runs fitted) | own paired t-CI (its seeds) | bound (90 %) | "
        + " | ".join(f"{t:.0%}" for t in targets)
        + " |"
    )
    md.append("|---|--:|--:|---|---|--:|" + "---|" * len(targets))
    for r in g.sort_values("seconds").to_dict("records"):
        own = r.get("own_interval") if isinstance(r.get("own_interval"), str) and r.get("own_interval") else "-"
        md.append(
            f"| {r['label']}{' (converged)' if r['converged'] else ''} | {r['runs']} | {r['seconds']:.3g} | {r['interval'] if not r['converged'] else '0 (the yardstick)'} | {own} | {100 * r['bound']:.2g} % | "
            + " | ".join(str(r[f"verdict_{t:g}"]) for t in targets)
            + " |"
        )
if ok:
    md.append(
        "\n#### deterministic comparison (one bed per seed; box |dx|/A0 and energy |dD|/E0, running maxima, against the finest step)\n"
    )
    times = list(cfg["deterministic"]["times"])
    md.append(
        "| engine | seed | setting | step / critical | CPU s | "
        + " | ".join(f"box @ {t:g} s" for t in times)
        + " | "
        + " | ".join(f"energy @ {t:g} s" for t in times)
        + " | parts at (s) |"
    )
    md.append("|---|--:|---|--:|--:|" + "--:|" * (2 * len(times) + 1))
    for r in table.sort_values(
        ["engine", "seed", "stiffness_scale", "fraction"], ascending=[True, True, False, True]
    ).to_dict("records"):
        name = labels.get(r["setting"], r["setting"]) + (f" [{r['variant']}]" if r["variant"] else "")
        md.append(
            f"| {r['engine']} | {r['seed']} | {name}{' (finest)' if r['finest'] else ''} | {r['fraction']:.4g} | {r['cpu_seconds']:.3g} | "
            + " | ".join(f"{r[f'box_error@{t:g}']:.2g}" for t in times)
            + " | "
            + " | ".join(f"{r[f'energy_error@{t:g}']:.2g}" for t in times)
            + f" | {r['parting_time']:.3g} |"
        )
    md.append("\norders fitted (a (f^p - f_finest^p), stiff steps):\n")
    for e, by_seed in summaries.items():
        for s, sm_ in by_seed.items():
            for when, o in sm_["orders"].items():
                md.append(
                    f"- {e} seed {s} at {when} s: box p = {o['box']['interval']}"
                    + (f"; energy p = {o['energy']['interval']}" if "energy" in o else "")
                    + f" (horizon {sm_['horizon']:.3g} s)"
                )
open(OUT / "tables.md", "w").write("\n".join(md) + "\n")
print("\n".join(md))
