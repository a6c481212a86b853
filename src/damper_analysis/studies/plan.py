"""What the pipeline plans, as tested Python (workflow/rules/common.smk only calls it): the
seeds x engines matrix of a study, the single-contact verification cases, and the check
of every case before any job starts.

A study's runs are the product of its cases and its `Matrix`: every engine on the first
`engine_seeds[engine]` of the study's seeds (all when not given), the cases outermost, then
the engines in their order, then the seeds. The run rule of every study is one
(workflow/rules/run.smk `run_case`, derived per study with `use rule ... with:`) and its
scene is a resolved file, so a study plans (case, engine, seed) triples and the overrides
that make each case's scene, nothing else.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from damper_analysis.studies import oblique
from damper_analysis.studies.tables import case_scene


@dataclass(frozen=True)
class Matrix:
    """The seeds x engines of a study (config `engines`, `seeds`, `engine_seeds`), and, under
    a seed plan (studies/seeds.py), each case's own seeds (`case_seeds`)."""

    engines: tuple[str, ...]
    seeds: tuple[int, ...]
    engine_seeds: Mapping[str, int] = field(default_factory=dict)
    case_seeds: Mapping[str, tuple[int, ...]] = field(default_factory=dict)
    # per engine, the only cases it runs (config accuracy.engine_cases; absent: every case)
    engine_cases: Mapping[str, frozenset[str]] = field(default_factory=dict)

    @classmethod
    def of(cls, engines: Iterable[str], block: Mapping[str, Any], study: str | None = None) -> Matrix:
        """The matrix of a config block with `seeds` (and `engine_seeds`, and `engine_cases`
        as study/case names, of which those of `study` are kept) over these engines."""
        only = {
            e: frozenset(c.split("/", 1)[1] for c in cases if c.split("/", 1)[0] == study)
            for e, cases in (block.get("engine_cases") or {}).items()
        }
        return cls(
            tuple(engines), tuple(int(s) for s in block["seeds"]), dict(block.get("engine_seeds") or {}), {}, only
        )

    def seeds_of(self, engine: str, case: str | None = None) -> tuple[int, ...]:
        """The seeds an engine runs (of a case: its own under a seed plan): all, or the first
        `engine_seeds[engine]`; none of a case the engine does not run (`engine_cases`)."""
        if case is not None and engine in self.engine_cases and case not in self.engine_cases[engine]:
            return ()
        seeds = self.case_seeds.get(case, self.seeds) if case is not None else self.seeds
        n = self.engine_seeds.get(engine)
        return tuple(seeds[:n]) if n else tuple(seeds)

    def runs(self, cases: Iterable[str]) -> list[tuple[str, str, int]]:
        """(case, engine, seed) of every run of these cases."""
        return [(c, e, s) for c in cases for e in self.engines for s in self.seeds_of(e, c)]


def restitution_cases(restitutions: Iterable[float]) -> dict[str, float]:
    """The single drops of the verification, by name: `e0.7` drops with restitution 0.7."""
    return {f"e{e:g}": float(e) for e in restitutions}


def restitution_overrides(e: float) -> dict:
    """The single-drop scene's overrides of a drop with restitution e (both contact types)."""
    return {"contact.restitution": {"particle_particle": e, "particle_wall": e}}


def oblique_cases(spec: Mapping[str, Any] | None) -> dict[str, oblique.Impact]:
    """The oblique impacts of the verification (studies/oblique.py), by name: `a70f0.3` at
    70 degrees with mu 0.3 on the wall, `a70f0` the same impact without friction (its
    normal rebound), `s70f0.3` on a sphere; each target at its speed."""
    out: dict[str, oblique.Impact] = {}
    given: Mapping[str, Any] = spec or {}
    for target in given.get("targets", []):
        speed = float(given["pair_speed"] if target == "sphere" else given["speed"])
        for angle in given["angles"]:
            impact = oblique.Impact(float(angle), float(given["friction"]), speed, target)
            out.update({impact.name: impact, impact.frictionless.name: impact.frictionless})
    return out


@dataclass(frozen=True)
class CaseCheck:
    """One case to check before any job starts: how messages name it, its base scene, its
    overrides, and the engines it runs on."""

    label: str
    base: str | Path
    overrides: dict
    engines: tuple[str, ...]


def check_cases(
    cases: Iterable[CaseCheck],
    options: Mapping[str, Mapping[str, Any]],
    validate: Callable[[Any, str, dict], Any] | None = None,
) -> int:
    """Resolve and validate every case on every engine it runs on, with that engine's
    options (config `engine_options`), now: a typo in any case or a bad engine option fails
    the planning (`snakemake -n` too), not a job hours later. A ValueError names the case.
    Returns how many (case, engine) pairs were checked."""
    if validate is None:
        from damper_analysis.studies.validation import validate as validate_scene

        validate = validate_scene
    checked = 0
    for c in cases:
        try:
            scene = case_scene(c.base, c.overrides)
            for engine in c.engines:
                validate(scene, engine, dict(options.get(engine) or {}))
                checked += 1
        except ValueError as err:  # SceneError, OptionError, StudyError
            raise ValueError(f"{c.label}: {err}") from None
    return checked
