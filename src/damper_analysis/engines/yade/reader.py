"""Reading what the YADE script wrote: its rows (the standard trace's columns, each
registered by the script piece of its effect), its TIMING and MIDSTEP report lines, and
its particle dump for ParaView."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd

from damper_analysis.engines.base import EngineError, RunPlan
from damper_analysis.results.paraview import POST, Frame, write_paraview
from damper_analysis.results.trace import MECHANISMS

RAW = "yade_trace.txt"  # the rows the script writes (whitespace table with a header)
FINAL = "yade_final.txt"  # particle positions at the end of the run
PARTICLES_DUMP = "particles.txt"  # the script's particle states in post/ (run option dump)


def parse_output(path: Path, log: Path | None = None) -> pd.DataFrame:
    """The script's rows as a standard trace table, with e_diss_total the sum of the
    mechanisms present (each already counted from the release)."""
    if not path.is_file():
        raise EngineError(f"yade wrote no output table {path.name}", log)
    table = pd.read_csv(path, sep=r"\s+")
    if table.empty or not np.all(np.isfinite(table.to_numpy(dtype=float))):
        raise EngineError(f"yade output {path.name} is empty or has non-finite values (NaN or inf)", log)
    present = [c for c in MECHANISMS if c in table.columns]
    table["e_diss_total"] = table[present].sum(axis=1)
    return table


def run_report(log: Path) -> tuple[int, float, int | None]:
    """(steps, seconds, mid-step samples) of the run from release, as the script's log
    reports them (samples None: a log without its MIDSTEP line)."""
    text = log.read_text(errors="replace")
    found = re.findall(r"^TIMING steps (\d+) seconds (\S+)", text, re.M)
    if not found:
        raise EngineError("yade finished without its TIMING line (the script did not complete)", log)
    samples = re.findall(r"^MIDSTEP samples (\d+)", text, re.M)
    return int(found[-1][0]), float(found[-1][1]), int(samples[-1]) if samples else None


def paraview_frames(plan: RunPlan, outdir: Path) -> Path:
    """post/damper.pvd and its frames from the script's particle dump (dump.py.j2)."""
    frames, lines = [], (Path(outdir) / POST / PARTICLES_DUMP).read_text().splitlines()
    k = 0
    while k < len(lines):
        _, t, n, box_x = lines[k].split()
        rows = np.array([ln.split() for ln in lines[k + 1 : k + 1 + int(n)]], dtype=float).reshape(int(n), 10)
        frames.append(Frame(float(t), rows[:, 0:3], rows[:, 3], rows[:, 4:7], rows[:, 7:10], float(box_x)))
        k += 1 + int(n)
    return write_paraview(outdir, frames, plan.scene.container.inner_size)
