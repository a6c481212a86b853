"""The markdown tables of docs/results/hypotheses/README.md ("2026-12-25: the paper's own contact law"): every set x study
on the headline measure (the crossing) and, for the paper's-law sets, their cases against Table 2.
Reads a hypothesis tables folder (results/hypotheses/ of a run: runs.csv, scores.csv,
verdicts.csv) and the 2026-12-24 runs' tables rescored (rescored/scores.csv, rescored/verdicts.csv).
Run from the repository root: python docs/results/hypotheses/paper_law/summary.py RESULTS_DIR"""

import sys
from pathlib import Path

import pandas as pd
import yaml

from damper_analysis.results.statistics import t_interval
from damper_analysis.studies.tables import study_table

OLD = Path("docs/results/hypotheses")
MEASURE = "crossing"


def verdict_cell(v: pd.DataFrame, name: str, study: str, engine: str) -> str:
    rows = v[(v["set"] == name) & (v["measure"] == MEASURE) & (v["engine"] == engine)]
    rows = rows[rows["test"].str.startswith(study + ":")]
    return "; ".join(f"{r.test.split(': ', 1)[1]}: **{r.verdict}**" for r in rows.itertuples()) or "-"


def table(scores: pd.DataFrame, verdicts: pd.DataFrame, names: list[str], engine: str = "reference") -> list[str]:
    studies = ["number", "material", "size"]
    out = [
        "| set | " + " | ".join(studies) + " | overall |",
        "|---|" + "---|" * (len(studies) + 1),
    ]
    for name in names:
        cells = []
        for st in studies:
            r = scores[(scores["set"] == name) & (scores["study"] == st) & (scores["engine"] == engine)]
            r = r[r["measure"] == MEASURE]
            if r.empty:
                cells.append("")
                continue
            r = r.iloc[0]
            order = (
                f"{r['order']}, tau {r['kendall_tau']:+.2f}, p {r['p_order']:.2f}"
                if isinstance(r["order"], str)
                else f"no order ({r['not_decayed']} did not decay in every seed)"
            )
            cells.append(f"{order}; {verdict_cell(verdicts, name, st, engine)}")
        o = verdicts[(verdicts["set"] == name) & (verdicts["measure"] == MEASURE) & (verdicts["test"] == "overall")]
        o = o[o["engine"] == engine]
        cells.append(o["verdict"].iloc[0] if len(o) else "-")
        out.append(f"| {name} | " + " | ".join(cells) + " |")
    return out


def against_table2(runs: pd.DataFrame, name: str, engine: str = "reference") -> list[str]:
    paper = study_table("config/studies/paper.yaml")
    out = [
        f"| study | case | ours ({engine}): crossing (s) | paper simulated | paper measured |",
        "|---|---|---|---|---|",
    ]
    g = runs[(runs["set"] == name) & (runs["engine"] == engine)]
    for st, study in paper.studies.items():
        for c, case in study.cases.items():
            v = g[(g["study"] == st) & (g["case"] == c)]["crossing_time"].dropna().to_numpy()
            if len(v) < 2:
                cell = f"{len(v)} of {int(((g['study'] == st) & (g['case'] == c)).sum())} decayed"
            else:
                iv = t_interval(v)
                cell = f"{iv.estimate:.2f} [{iv.low:.2f}, {iv.high:.2f}] ({iv.label()})"
            out.append(f"| {st} | {c} | {cell} | {case.paper_simulated} | {case.paper_measured} |")
    return out


def main(results: Path) -> None:
    new_scores, new_verdicts = pd.read_csv(results / "scores.csv"), pd.read_csv(results / "verdicts.csv")
    old_scores = pd.read_csv(OLD / "rescored" / "scores.csv")
    old_verdicts = pd.read_csv(OLD / "rescored" / "verdicts.csv")
    new = list(dict.fromkeys(new_scores["set"]))
    old = [s for s in dict.fromkeys(old_scores["set"]) if s not in new]
    scores = pd.concat([old_scores[old_scores["set"].isin(old)], new_scores], ignore_index=True)
    verdicts = pd.concat([old_verdicts[old_verdicts["set"].isin(old)], new_verdicts], ignore_index=True)
    print("\n".join(table(scores, verdicts, old + new)))
    runs = pd.read_csv(results / "runs.csv")
    for name in new:
        for engine in dict.fromkeys(runs[runs["set"] == name]["engine"]):
            print(f"\n{name}, {engine}:\n" + "\n".join(against_table2(runs, name, engine)))
    head = yaml.safe_load((results / "headline.yaml").read_text())
    print("\ncalibrations:", yaml.safe_dump(head.get("calibrations"), sort_keys=False))


if __name__ == "__main__":
    main(Path(sys.argv[1]))
