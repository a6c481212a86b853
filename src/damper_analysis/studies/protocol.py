"""What a study is: the one small interface every study of the pipeline follows.

A study is
- a *spec*: its file (config/studies/<study>.yaml), read by the strict YAML loader (a key
  given twice is an error) and validated by a pydantic model (`Spec`, `load_spec`: a key
  it does not know, a wrong type or a value out of range is an error naming the field,
  before any engine starts);
- the *runs* it plans (`Run`): each a base scene and the overrides that make its scene, on
  one engine, at one packing seed, in a run folder named by its keys; the pipeline resolves
  each scene once (a rule derived from `resolve_scene`) and runs it with the one run rule
  (workflow/rules/run.smk `run_case`, derived with `use rule ... with:`);
- its *tables*, computed from the runs' metrics (results/metrics.py `Metrics`) by its
  module (a thin workflow script writes them);
- its *figures*, in its module of studies/figures/ (`figures`: the module's dotted name).

`StudyProtocol` is that interface; studies/stability.py, studies/forced.py and
studies/hypotheses/ follow it (`planned_runs`). CONTRIBUTING.md "Adding a study" is the checklist.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, TypeVar

from pydantic import BaseModel, ConfigDict, ValidationError

from damper_analysis.model.yamlio import YamlError, load_yaml
from damper_analysis.studies.tables import StudyError

S = TypeVar("S", bound="Spec")


class Spec(BaseModel):
    """The base of every study file's model: no key it does not declare, no coercion of a
    string into a number (a study file is written by hand)."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


def load_spec(path: str | Path, model: type[S], what: str = "study file") -> S:
    """A study file read by the strict loader and validated by `model`; a StudyError naming
    the file and every field that is wrong, with the value and what is allowed."""
    path = Path(path)
    try:
        data = load_yaml(path, what)
    except YamlError as err:
        raise StudyError(str(err)) from None
    return validate_spec(data, model, path, what)


def validate_spec(data: Any, model: type[S], path: str | Path, what: str = "study file") -> S:
    """The data of a study file validated by `model` (load_spec, for a file already read);
    a StudyError naming the file and every field that is wrong."""
    if not isinstance(data, dict):
        raise StudyError(f"{what} {path}: the top level must be a mapping")
    try:
        return model.model_validate(data)
    except ValidationError as err:
        # a field's error shows the value; a check across fields (top level) names its values itself
        lines = [
            f"  {'.'.join(str(p) for p in e['loc'])}: {e['msg']} (got {e.get('input')!r})"
            if e["loc"]
            else f"  (top level): {e['msg']}"
            for e in err.errors()
        ]
        raise StudyError(f"invalid {what} {path}:\n" + "\n".join(lines)) from None


@dataclass(frozen=True)
class Run:
    """One planned run: its keys (the run folder's wildcards: case, engine, seed, ...), the
    base scene and the overrides that make its scene."""

    keys: Mapping[str, Any]
    base: Path
    overrides: dict = field(default_factory=dict)

    @property
    def engine(self) -> str:
        return str(self.keys["engine"])


class StudyProtocol(ABC):
    """A study of the pipeline (module docstring): its spec, its runs, its tables, its
    figures beside it."""

    # the module that draws its figures (studies/figures/<study>.py; matplotlib is imported
    # there only); "" for a study whose report is a table
    figures: ClassVar[str]

    @abstractmethod
    def planned_runs(self, engines: Iterable[str]) -> list[Run]:
        """Every run of the study on these engines (the pipeline's, less those it does not
        run), in a fixed order."""
