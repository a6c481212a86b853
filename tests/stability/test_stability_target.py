"""The pipeline's stability target (workflow/rules/stability.smk), dry-run only: it plans
one full run of every hard case on every engine the case lists, and the table; it is not
part of `rule all`. No engine runs here."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import yaml

from damper_analysis.studies.stability import load_cases

REPO = Path(__file__).resolve().parents[2]
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))


def dry_run(workdir: Path, *targets: str, config: Path = REPO / "config" / "config.yaml") -> str:
    cmd = [
        SNAKEMAKE,
        "-s",
        str(REPO / "Snakefile"),
        "--directory",
        str(workdir),
        "--configfile",
        str(config),
        "--cores",
        "1",
        "-n",
        *targets,
    ]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    return out.stdout + out.stderr


def planned(text: str, rule: str) -> int:
    found = re.search(rf"^{rule}\s+(\d+)$", text, re.M)
    return int(found.group(1)) if found else 0


def test_target_plans_every_case_on_every_engine_it_lists(default_plan):
    engines = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["stability"]["engines"]
    expected = sum(1 for c in load_cases() for e in engines if e in c.engines)
    assert expected >= 28  # nine cases on three engines, ten_thousand on the reference only
    text = default_plan["targets"]
    assert planned(text, "run_stability_case") == expected
    assert planned(text, "stability_table") == 1


def test_target_is_not_part_of_rule_all(default_plan):
    text = default_plan["all"]
    assert planned(text, "all") == 1 and planned(text, "run_stability_case") == 0


def test_engines_come_from_the_config(tmp_path):
    # stability.engines: [reference] keeps every case, drops the other engines' runs
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    cfg["stability"]["engines"] = ["reference"]
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(cfg))
    assert planned(dry_run(tmp_path, "stability", config=path), "run_stability_case") == len(load_cases())
