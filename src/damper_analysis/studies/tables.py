"""Case tables: studies of a base scene, each a set of cases given as scene overrides.

A study file (config/studies/*.yaml, schema workflow/schemas/study.schema.yaml) names a
base scene and, per study, a few cases. Each case is the base scene with the study's and
the case's overrides (nested or dotted keys, as `load_scene` takes them); the pipeline
runs every case on every engine for several packing seeds. A case may carry the paper's
values (`paper: {simulated, measured}`, decay times in s) and a study may name the case
the calibration fits (`fit:`); its other cases are predictions.

Override order, later wins: the pipeline config's `overrides` (defaults for every case,
e.g. a coarser step), the study's, the case's, the packing seed, and last the calibrated
value of the one fitted parameter. A None value removes the key from the base scene.
The one override key that is not a scene field, `stiffness_scale`, softens every
material when the case is resolved (damper_analysis.softening).
Relative paths in a study file are relative to that file.

A study may also (or instead) give a `grid:` of dotted keys, each with a list of values:
one case per point of their cartesian product (in key order, the last key varying
fastest), named from the values, `count30_particle_wall0p1` (the key's last part and the
value, `.` as `p`, `-` as `m`; the whole key when two keys end alike), labelled
`count=30, particle_wall=0.1`, with the study's overrides under the point's.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from damper_analysis.model.names import LONGEST_MADE, check_name
from damper_analysis.model.overrides import override
from damper_analysis.model.scene import Scene, load_scene
from damper_analysis.model.yamlio import load_mapping

SEED_KEY = "particles.seed"


class StudyError(ValueError):
    """A study table that cannot be expanded; the message names the study and case."""


@dataclass(frozen=True)
class Case:
    """One row of a study: its overrides of the base scene and what the paper reports."""

    study: str
    name: str
    label: str
    overrides: dict
    paper_simulated: float | None = None
    paper_measured: float | None = None

    @property
    def key(self) -> str:
        return f"{self.study}/{self.name}"


@dataclass(frozen=True)
class Study:
    """A set of cases varying one thing (e.g. the number of spheres)."""

    name: str
    title: str
    variable: str
    base: Path
    cases: dict[str, Case]
    fit: str | None = None
    fit_target: float | None = None
    description: str = ""

    def case(self, name: str) -> Case:
        if name not in self.cases:
            raise StudyError(f"study {self.name!r} has no case {name!r}; it has: {', '.join(self.cases)}")
        return self.cases[name]

    @property
    def target(self) -> float | None:
        """The decay time (s) the calibration fits on the `fit` case: `fit_target` if
        given, else the paper's simulated value of that case."""
        if self.fit is None:
            return None
        return self.fit_target if self.fit_target is not None else self.cases[self.fit].paper_simulated

    def role(self, case: str) -> str:
        """'fitted' for the case the calibration matched to the paper, else 'predicted'."""
        return "fitted" if case == self.fit else "predicted"

    def paper_order(self) -> list[str] | None:
        """Cases sorted by the paper's simulated decay time (the trend to reproduce)."""
        values = {n: c.paper_simulated for n, c in self.cases.items() if c.paper_simulated is not None}
        if len(values) < len(self.cases):
            return None
        return sorted(values, key=values.__getitem__)


@dataclass(frozen=True)
class StudyTable:
    """A whole study file."""

    path: Path
    studies: dict[str, Study]
    assumptions: dict[str, str] = field(default_factory=dict)

    def study(self, name: str) -> Study:
        if name not in self.studies:
            raise StudyError(f"no study {name!r} in {self.path}; it has: {', '.join(self.studies)}")
        return self.studies[name]


def value_label(value: Any) -> str:
    """A value as a name part: 0.5 -> 0p5, 10.0 -> 10, -2e-05 -> m2em05, steel_45Mn2 as is."""
    text = f"{value:g}" if isinstance(value, (int, float)) and not isinstance(value, bool) else str(value)
    return re.sub(r"[^A-Za-z0-9_]", "_", text.replace(".", "p").replace("-", "m").replace("+", ""))


def grid_cases(study: str, grid: Any, common: dict, where: Path) -> dict[str, tuple[str, dict]]:
    """{case name: (label, overrides)} of every point of a study's `grid:` (see the module
    docstring); StudyError naming the key for a grid that is not a mapping of lists of
    plain values."""
    if not isinstance(grid, dict) or not grid:
        raise StudyError(f"study {study!r} in {where}: `grid` must map dotted keys to lists of values (got {grid!r})")
    for key, values in grid.items():
        if not isinstance(values, list) or not values:
            raise StudyError(f"study {study!r} in {where}: grid.{key} must be a non-empty list (got {values!r})")
        bad = [v for v in values if isinstance(v, (dict, list)) or v is None]
        if bad:
            raise StudyError(
                f"study {study!r} in {where}: grid.{key} holds {bad[0]!r}; allowed: numbers, strings, booleans"
            )
    keys = list(grid)
    short = [str(k).rsplit(".", 1)[-1] for k in keys]
    if len(set(short)) < len(short):  # two keys end alike: name by the whole key
        short = [str(k).replace(".", "_") for k in keys]
    out: dict[str, tuple[str, dict]] = {}
    for point in itertools.product(*(grid[k] for k in keys)):
        name = check_name(
            "_".join(f"{s}{value_label(v)}" for s, v in zip(short, point)),
            f"study {study!r} in {where}: grid point {list(point)}",
            StudyError,
            longest=LONGEST_MADE,
        )
        if name in out:
            raise StudyError(f"study {study!r} in {where}: grid values {point} repeat the case name {name!r}")
        label = ", ".join(f"{s}={v}" for s, v in zip(short, point))
        out[name] = (label, compose(common, dict(zip(keys, point))))
    return out


def _relative_to(path: str, anchor: Path) -> Path:
    p = Path(path)
    return p if p.is_absolute() else anchor.parent / p


def study_table(path: str | Path) -> StudyTable:
    """Read a study file; raises StudyError for a missing base scene or fit case."""
    path = Path(path)
    raw = load_mapping(path, "study file", StudyError)
    if "studies" not in raw:
        raise StudyError(f"study file {path}: needs a top-level `studies:` mapping")
    default_base = raw.get("base")
    studies = {}
    for sname, s in raw["studies"].items():
        check_name(sname, f"study file {path}: studies.{sname}", StudyError)  # a folder of the results
        base_text = s.get("base", default_base)
        if base_text is None:
            raise StudyError(f"study {sname!r} in {path}: no base scene (give `base:` at the top or in the study)")
        base = _relative_to(base_text, path)
        if not base.is_file():
            raise StudyError(f"study {sname!r} in {path}: base scene {base} does not exist")
        common = s.get("overrides") or {}
        if not s.get("cases") and not s.get("grid"):
            raise StudyError(f"study {sname!r} in {path}: give `cases:`, a `grid:` or both")
        cases = {}
        for cname, c in (s.get("cases") or {}).items():
            check_name(cname, f"study {sname!r} in {path}: cases.{cname}", StudyError)
            paper = c.get("paper") or {}
            cases[cname] = Case(
                study=sname,
                name=cname,
                label=str(c.get("label", cname)),
                overrides=compose(common, c.get("overrides")),
                paper_simulated=paper.get("simulated"),
                paper_measured=paper.get("measured"),
            )
        for cname, (label, overrides) in grid_cases(sname, s["grid"], common, path).items() if s.get("grid") else ():
            if cname in cases:
                raise StudyError(f"study {sname!r} in {path}: grid case {cname!r} is also an explicit case")
            cases[cname] = Case(study=sname, name=cname, label=label, overrides=overrides)
        fit = s.get("fit")
        if fit is not None and fit not in cases:
            raise StudyError(
                f"study {sname!r} in {path}: fit case {fit!r} is not one of its cases ({', '.join(cases)})"
            )
        study = Study(
            name=sname,
            title=s.get("title", sname),
            variable=s.get("variable", sname),
            base=base,
            cases=cases,
            fit=fit,
            fit_target=s.get("fit_target"),
            description=s.get("description", ""),
        )
        if fit is not None and study.target is None:
            raise StudyError(
                f"study {sname!r} in {path}: fit case {fit!r} has no paper.simulated and no fit_target is given"
            )
        studies[sname] = study
    return StudyTable(path=path, studies=studies, assumptions=raw.get("assumptions") or {})


def merge_tables(paths: list[str | Path]) -> dict[str, Study]:
    """All studies of several study files; a study name may appear only once."""
    out: dict[str, Study] = {}
    for p in paths:
        for name, study in study_table(p).studies.items():
            if name in out:
                raise StudyError(f"study {name!r} is defined twice (again in {p})")
            out[name] = study
    return out


def compose(*layers: dict | None) -> dict:
    """Override layers combined into one nested mapping, later layers winning, by the one
    override function (model.overrides.override: dotted keys, list indices); a None
    (remove this key of the base scene) is kept, so that `load_scene` still removes the
    key when it applies the result."""
    out: dict = {}
    for layer in layers:
        out = override(out, layer or {}, keep_removals=True)
    return out


def case_overrides(case: Case, seed: int, extra: dict | None = None, calibrated: dict | None = None) -> dict:
    """The overrides of the base scene for one case at one packing seed (see the module
    docstring for the order): `extra` (the pipeline config's) first, then the case's, the
    seed, and `calibrated` ({dotted parameter: value}) last."""
    return compose(extra, case.overrides, {SEED_KEY: int(seed)}, calibrated)


def resolve_case(
    study: Study, case: str, seed: int, extra: dict | None = None, calibrated: dict | None = None
) -> Scene:
    """The validated scene of one case at one seed (raises SceneError naming the field)."""
    return case_scene(study.base, case_overrides(study.case(case), seed, extra, calibrated))


def case_scene(base: str | Path, overrides: dict | None = None) -> Scene:
    """The validated scene of a base scene with override layers (as `compose` makes
    them), the softening transform (`stiffness_scale`) applied last."""
    from damper_analysis.model.softening import KEY, softened

    layers = compose(overrides)
    scale = layers.pop(KEY, 1.0)  # a transform of the materials, not a scene field
    return softened(load_scene(base, layers), scale)


def read_calibration(path: str | Path) -> dict[str, Any]:
    """The fitted parameter of a calibration file as {dotted key: value}."""
    data = load_mapping(path, "calibration file", StudyError)
    return {data["parameter"]: data["value"]}


def write_resolved_scene(
    base: str | Path, overrides: dict, out: str | Path, *, calibration: str | Path | None = None
) -> Scene:
    """Resolve one case (base scene + overrides + the calibrated value, if a calibration
    file is given), check its time step, and write it with materials inlined: the exact,
    engine-independent input of every run of that case."""
    from damper_analysis.model.derived import stable_derived
    from damper_analysis.model.scene import dump_scene

    extra = read_calibration(calibration) if calibration else None
    scene = case_scene(base, compose(overrides, extra))
    stable_derived(scene)  # refuse an unstable step here, before any engine starts
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".part")
    dump_scene(scene, tmp)
    tmp.replace(out)
    return scene


def dotted_get(data: dict, key: str) -> Any:
    """`data['a']['b']` for key 'a.b' (None if absent)."""
    for part in key.split("."):
        if not isinstance(data, dict) or part not in data:
            return None
        data = data[part]
    return data
