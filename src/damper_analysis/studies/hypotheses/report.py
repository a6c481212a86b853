"""The hypothesis study's report tables: what the workflow's tables and figures take of a
set, the study's CPU time, and the HTML table of the report."""

from __future__ import annotations

import html
from typing import Any

import pandas as pd

from damper_analysis.studies.hypotheses.spec import HypothesisSet, HypothesisStudy

# -- tables for the report ---------------------------------------------------------------------------


def study_info(s: HypothesisSet) -> dict:
    """A set's studies as the crosscheck/threshold tables take them."""
    return {
        name: {
            "title": st.title,
            "fit": st.fit,
            "cases": {
                c.name: {"label": c.label, "paper_simulated": c.paper_simulated, "role": st.role(c.name)}
                for c in st.cases.values()
            },
        }
        for name, st in s.studies.items()
    }


def cpu_seconds(run_benchmarks: list[str], calibration_benchmarks: list[str]) -> dict:
    """CPU time of the study from the Snakemake benchmark files (the last attempt of each
    job): runs, calibrations and their sum, in s."""

    def total(files: list[str]) -> float:
        return float(sum(pd.read_csv(f, sep="\t").iloc[-1]["cpu_time"] for f in files))

    runs, cal = total(run_benchmarks), total(calibration_benchmarks)
    return {"runs": runs, "calibrations": cal, "total": runs + cal, "n_runs": len(run_benchmarks)}


def plain(x: Any) -> Any:
    """YAML-safe values (numpy scalars and tuples to Python)."""
    if isinstance(x, dict):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    if hasattr(x, "item"):
        return x.item()
    return x


def html_table(hs: HypothesisStudy, scores: pd.DataFrame, verdicts: pd.DataFrame, headline: dict) -> str:
    """Sets x studies: tau, p(order) and rms_log of each set's headline measure, on each
    engine; then every verdict with its evidence. Every text from the study file or the
    runs is escaped (a title holding `<script>` is shown, not run)."""
    esc = html.escape
    studies = list(dict.fromkeys(st for s in hs.sets.values() for st in s.studies))
    head = "".join(f"<th>{esc(st)}</th>" for st in studies)
    lines = [
        "<html><head><meta charset='utf-8'><style>td,th{padding:2px 8px;border-bottom:1px solid #ccc;"
        "vertical-align:top}table{border-collapse:collapse;font-family:sans-serif;font-size:13px}</style></head><body>",
        "<h3>What reproduces the paper</h3>",
        f"<p>Headline decay measure: <b>{esc(str(headline.get('headline', '-')))}</b>. Cell: Kendall tau of the order of the "
        "seed means against the paper's / probability of the paper's full order over bootstrap resamples of the "
        f"packing seeds / RMS of log(T/T_fit) - log(P/P_fit) over the predicted cases; {len(hs.seeds)} seeds.</p>",
        f"<table><tr><th>set</th><th>engine</th><th>measure</th>{head}<th>overall verdict</th></tr>",
    ]
    for name, s in hs.sets.items():
        for engine in hs.engines_of(name):
            sel = scores[(scores["set"] == name) & (scores["engine"] == engine) & (scores["measure"] == s.measure)]
            cells = []
            for st in studies:
                hit = sel[sel["study"] == st]
                if hit.empty:
                    cells.append("<td>-</td>")
                    continue
                r = hit.iloc[0]
                cells.append(
                    f"<td>{r['kendall_tau']:+.2f} / {r['p_order']:.2f} / {r['rms_log']:.3f}<br>"
                    f"<small>{esc(str(r['order']))}</small></td>"
                )
            v = verdicts[(verdicts["set"] == name) & (verdicts["engine"] == engine) & (verdicts["test"] == "overall")]
            verdict = v["verdict"].iloc[0] if len(v) else "-"
            lines.append(
                f"<tr><td><b>{esc(name)}</b><br><small>{esc(s.title)}</small></td><td>{esc(engine)}</td>"
                f"<td>{esc(s.measure)}</td>{''.join(cells)}<td>{esc(str(verdict))}</td></tr>"
            )
    lines.append(
        "</table><h4>Verdicts (criteria stated in the study file before the runs)</h4><table>"
        "<tr><th>set</th><th>engine</th><th>test</th><th>verdict</th><th>evidence</th></tr>"
    )
    for _, r in verdicts.iterrows():
        lines.append(
            "<tr>"
            + "".join(f"<td>{esc(str(r[k]))}</td>" for k in ("set", "engine", "test", "verdict"))
            + f"<td><small>{esc(str(r['evidence']))}</small></td></tr>"
        )
    lines.append("</table>")
    refused = headline.get("refused") or {}
    if refused:
        lines.append("<h4>Cases a set cannot run</h4><ul>")
        for name, cases in refused.items():
            for key, msg in cases.items():
                lines.append(f"<li>{esc(name)}: {esc(str(key))}: <small>{esc(str(msg))}</small></li>")
        lines.append("</ul>")
    lines.append("</body></html>")
    return "\n".join(lines) + "\n"
