"""Every interval the project reports says what it is: its level, kind and n.

The README, the committed results (docs/results/) and the config's comments are read as a
reviewer reads them: a bare plus-minus (which once printed 1 standard error beside text that
said 2) is refused; every interval label ("95 % paired t-CI", results/statistics.py
`LABEL`) carries its n; a signed interval "[-0.11, +1.42]" stands under such a label (in its
sentence, or its table column's header); and a results table with interval columns carries
the interval's kind and n."""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd
import pytest

from damper_analysis.results.statistics import LABEL

REPO = Path(__file__).resolve().parent.parent
BARE = re.compile(r"±|\+/-|&plusmn;")
N = re.compile(r"\bn = \d")
SIGNED_PAIR = re.compile(r"\[[+-]\d[\d.]*( %)?, [+-]\d[\d.]*( %)?\]")
TEXT = ("*.md", "*.txt", "*.yaml", "*.yml")


def _files(patterns: tuple[str, ...]) -> list[Path]:
    out = [REPO / "README.md"]
    for root in (REPO / "docs" / "results", REPO / "config"):
        for pattern in patterns:
            out += sorted(root.rglob(pattern))
    return out


def _paragraphs(text: str) -> list[str]:
    """Prose paragraphs (wrapped lines joined), each table cell on its own."""
    out, para = [], []
    for line in text.splitlines():
        if line.lstrip().startswith("|"):
            out += [c.strip() for c in line.strip().strip("|").split("|")]
        elif line.strip():
            para.append(line.strip().lstrip("#").strip())
            continue
        if para:
            out.append(" ".join(para))
            para = []
    if para:
        out.append(" ".join(para))
    return out


def _labelled(text: str) -> bool:
    """Whether `text` names an interval's level and kind (LABEL) and its n."""
    return bool(LABEL.search(text) and N.search(text))


def _tables(text: str) -> list[list[list[str]]]:
    """The markdown tables of `text`: rows of cells, the header first."""
    tables, rows = [], []
    for line in [*text.splitlines(), ""]:
        if line.lstrip().startswith("|"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if not all(re.fullmatch(r":?-+:?", c) for c in cells):
                rows.append(cells)
        elif rows:
            tables.append(rows)
            rows = []
    return tables


def unlabelled_intervals(text: str) -> list[str]:
    """Signed intervals ("[-0.11, +1.42]") whose sentence (a prose paragraph) or table cell
    and column header do not say their level, kind and n."""
    bad = []
    prose = "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("|"))
    for para in _paragraphs(prose):
        if SIGNED_PAIR.search(para) and not _labelled(para):
            bad.append(para[:100])
    for table in _tables(text):
        header = table[0]
        for row in table[1:]:
            for j, cell in enumerate(row):
                head = header[j] if j < len(header) else ""
                if SIGNED_PAIR.search(cell) and not (_labelled(cell) or _labelled(head)):
                    bad.append(f"column {head!r}: {cell[:60]}")
    return bad


def problems(text: str) -> list[str]:
    out = [
        f"bare plus-minus {m.group(0)!r} in ...{text[max(m.start() - 40, 0) : m.end() + 20]!r}"
        for m in BARE.finditer(text)
    ]
    return out + [f"interval without its kind and n: {b!r}" for b in unlabelled_intervals(text)]


@pytest.mark.parametrize("path", _files(TEXT), ids=lambda p: str(p.relative_to(REPO)))
def test_every_interval_in_the_docs_says_what_it_is(path):
    found = problems(path.read_text(errors="replace"))
    assert not found, f"{path.relative_to(REPO)}:\n" + "\n".join(found[:10])


INTERVAL_COLUMN = re.compile(r"(^|_)ci\d*(_|$)|_low$|_high$|^interval$")


@pytest.mark.parametrize(
    "path", sorted((REPO / "docs" / "results").rglob("*.csv")), ids=lambda p: str(p.relative_to(REPO))
)
def test_every_results_table_with_intervals_carries_their_kind_and_n(path):
    table = pd.read_csv(path, dtype=str, keep_default_na=False)
    columns = list(table.columns)
    if any(INTERVAL_COLUMN.search(c) for c in columns):
        assert any("kind" in c for c in columns), f"{path.name}: interval columns without the interval's kind"
        assert any(c == "n" or c.startswith("n_") for c in columns), f"{path.name}: interval columns without n"
    found = [f"bare plus-minus: {c[:80]!r}" for c in table.to_numpy().ravel() if BARE.search(str(c))]
    found += [
        f"interval without its kind and n: {c[:80]!r}"
        for c in table.to_numpy().ravel()
        if SIGNED_PAIR.search(str(c)) and not _labelled(str(c))
    ]
    assert not found, f"{path.name}:\n" + "\n".join(found[:10])


def test_the_check_catches_what_it_is_for():
    """The rules themselves, on text that breaks each."""
    assert problems("n100 - n70 +0.003 ± 0.013 s")
    assert problems("ceramic - steel +0.57 +/- 0.09 s (2 SE)")
    assert problems("the difference, 95 % paired t-CI [+0.37, +0.77], over the seeds")  # no n
    assert problems("the difference +0.57 s [+0.37, +0.77] (2 SE, n = 6)")  # n but no kind
    assert problems("the difference +0.57 s [+0.37, +0.77], n = 6")  # no kind
    assert problems("| case | difference |\n|---|---|\n| a | +0.57 [+0.37, +0.77] |")  # column without kind
    assert not problems("the difference +0.57 s, 95 % paired t-CI [+0.37, +0.77], n = 6")
    assert not problems("| case | difference (95 % paired t-CI, n = 6) |\n|---|---|\n| a | +0.57 [+0.37, +0.77] |")
    assert not problems("a wrapped sentence, 95 % paired t-CI [+0.37,\n+0.77], n = 6, goes on")
    assert not problems("agrees when the 90 % t-CI of the difference lies inside the margin")  # the rule, no interval
