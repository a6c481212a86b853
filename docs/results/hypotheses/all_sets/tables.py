"""Every hypothesis set (old and new) x study x engine in one table: the order of the seed
means, Kendall tau against the paper's order, p = the share of bootstrap resamples of the
seeds in the paper's full order, each stated test's verdict with its intervals (95 % paired
t-CIs with n, Holm p over the set), and whether the verdict replicates on a second,
disjoint seed sample. Read from the folders beside this one, as each was measured:
    rescored/                 the 11 sets of 2026-12-24, rescored with the 2026-12-25 rules
    paper_law/                the paper's law, seeds 1-6 (reference)
    paper_law_second_sample/  the same sets on seeds 7-12 (replication.csv)
    paper_law_liggghts/       eq. 2 confirmed on LIGGGHTS, seeds 1-6
    release_amplitude/        the release-amplitude sets, seeds 1-6 (reference)
A folder that is not there is left out. Writes table.csv (both measures) and table.md (the
headline measure, the crossing, with the set's own measure's verdicts beside). Run from
the repository root:
    python docs/results/hypotheses/all_sets/tables.py docs/results/hypotheses/all_sets"""

import sys
from pathlib import Path

import pandas as pd

HERE = Path("docs/results/hypotheses")
SOURCES = ["rescored", "paper_law", "paper_law_liggghts", "release_amplitude"]
REPLICATION = ["paper_law_second_sample/replication.csv"]
STUDIES = ["number", "material", "size"]
HEADLINE = "crossing"


def read(folder: str, name: str) -> pd.DataFrame:
    f = HERE / folder / name
    return pd.read_csv(f).assign(source=folder) if f.exists() else pd.DataFrame()


def replication() -> pd.DataFrame:
    frames = [pd.read_csv(HERE / f) for f in REPLICATION if (HERE / f).exists()]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def rows() -> pd.DataFrame:
    scores = pd.concat([read(s, "scores.csv") for s in SOURCES], ignore_index=True)
    verdicts = pd.concat([read(s, "verdicts.csv") for s in SOURCES], ignore_index=True)
    # a set x engine measured in a later folder replaces an earlier one's rows
    last = scores.groupby(["set", "engine"])["source"].last().to_dict()
    scores = scores[[last.get((r.set, r.engine)) == r.source for r in scores.itertuples()]]
    verdicts = verdicts[[last.get((r.set, r.engine)) == r.source for r in verdicts.itertuples()]]
    rep = replication()
    rep_of = {(r.set, r.engine, r.measure, r.test): r.replication for r in rep.itertuples()} if len(rep) else {}
    out = []
    for s in scores[scores["measure"].isin(["crossing", "fit", "knee"])].itertuples():
        v = verdicts[
            (verdicts["set"] == s.set)
            & (verdicts["engine"] == s.engine)
            & (verdicts["measure"] == s.measure)
            & verdicts["test"].str.startswith(s.study + ":")
        ]
        base = {
            "set": s.set,
            "study": s.study,
            "engine": s.engine,
            "measure": s.measure,
            "own_measure": bool(s.headline),
            "order": s.order if isinstance(s.order, str) else f"no order ({s.not_decayed} did not decay in every seed)",
            "paper_order": s.paper_order,
            "kendall_tau": s.kendall_tau,
            "p_order": s.p_order,
            "n_seeds": s.n_seeds,
            "source": s.source,
        }
        if v.empty:
            out.append({**base, "test": "", "verdict": "", "evidence": "", "replication": ""})
        for t in v.itertuples():
            key = (s.set, s.engine, s.measure, t.test)
            out.append(
                {
                    **base,
                    "test": t.test.split(": ", 1)[1],
                    "verdict": t.verdict,
                    "evidence": t.evidence if isinstance(t.evidence, str) else "",
                    "replication": rep_of.get(key, "no second sample"),
                }
            )
    table = pd.DataFrame(out)
    overall = verdicts[verdicts["test"] == "overall"][["set", "engine", "measure", "verdict"]]
    overall = overall.rename(columns={"verdict": "overall"})
    return table.merge(overall, on=["set", "engine", "measure"], how="left")


def cell(g: pd.DataFrame) -> str:
    r = g.iloc[0]
    tau = f"tau {r.kendall_tau:+.2f}, p {r.p_order:.2f}" if pd.notna(r.kendall_tau) else "no tau"
    tests = [
        f"{t.test}: **{t.verdict}**" + (f" ({t.evidence})" if t.evidence else "") + rep(t.replication)
        for t in g.itertuples()
        if t.test
    ]
    return "; ".join([f"{r.order}, {tau}", *tests])


def rep(r: str) -> str:
    return "" if r in ("", "no second sample") else f" [seeds 7-12: {r}]"


def markdown(table: pd.DataFrame) -> str:
    head = table[table["measure"] == HEADLINE]
    own = table[table["own_measure"] & (table["measure"] != HEADLINE)]
    lines = [
        "| set | engine | study | the crossing (order, tau, p; verdicts with intervals) | own measure's verdict | overall (crossing / own) |",
        "|---|---|---|---|---|---|",
    ]
    for (name, engine), g in head.groupby(["set", "engine"], sort=False):
        for st in STUDIES:
            gs = g[g["study"] == st]
            if gs.empty:
                continue
            o = own[(own["set"] == name) & (own["engine"] == engine) & (own["study"] == st)]
            own_cell = "; ".join(f"{t.test}: {t.verdict}{rep(t.replication)}" for t in o.itertuples() if t.test)
            own_all = o["overall"].iloc[0] if len(o) else "-"
            own_cell = f"{o['measure'].iloc[0]}: {own_cell}" if len(o) else "-"
            lines.append(
                f"| {name} | {engine} | {st} | {cell(gs)} | {own_cell} | {gs['overall'].iloc[0]} / {own_all} |"
            )
    return "\n".join(lines) + "\n"


def main(out: Path) -> None:
    table = rows()
    out.mkdir(parents=True, exist_ok=True)
    table.to_csv(out / "table.csv", index=False)
    (out / "table.md").write_text(markdown(table))
    print(f"{table[['set', 'engine']].drop_duplicates().shape[0]} set x engine, {len(table)} rows")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
