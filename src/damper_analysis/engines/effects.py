"""An engine's effects, each described once: the registry both file-writing adapters
(engines/liggghts/effects.py, engines/yade/effects.py) are made of.

An `Effect` is a physical mechanism of the scene (gravity, friction, the box damper, ...)
or a run option that writes something (max_overlap, dump) as one engine sees it: when it
is on (`on(plan)`), the template keys its piece reads (`context`), the trace columns it
provides, each with where it comes from (`Column.doc`, the sidecar's `columns_doc`) and,
where the engine's raw output is not the column itself, how it is read (`Column.read`),
and its mapping note (`mapping`: a scene -> engine translation that is not one-to-one,
the sidecar's `mappings`). An effect that is off adds no key, no column and no note.

The pieces compose by `compose`: a key two effects both give is an error, never a
silent last-one-wins, so the order of a registry never changes what an engine is given.
Nested mappings merge (the free box gives `box.mass`, the damper `box.damper`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from damper_analysis.engines.base import RunPlan

Reader = Callable[[pd.DataFrame, RunPlan], np.ndarray]


def _nothing(plan: RunPlan) -> dict:
    return {}


@dataclass(frozen=True)
class Column:
    """A trace column an effect provides: its doc line (a text, or one computed from the
    plan) and, when the engine's raw rows do not hold it under its own name, how it is read."""

    name: str
    doc: str | Callable[[RunPlan], str]
    read: Reader | None = None

    def describe(self, plan: RunPlan) -> str:
        return self.doc if isinstance(self.doc, str) else self.doc(plan)

    def value(self, rows: pd.DataFrame, plan: RunPlan) -> np.ndarray:
        return rows[self.name].to_numpy() if self.read is None else self.read(rows, plan)


@dataclass(frozen=True)
class Effect:
    """One effect as one engine sees it (module docstring)."""

    name: str
    on: Callable[[RunPlan], bool]
    context: Callable[[RunPlan], dict] = _nothing
    columns: tuple[Column, ...] = ()
    mapping: Callable[[RunPlan], dict] = _nothing


class RegistryError(RuntimeError):
    """Two effects give the same template key or mapping note: a defect of a registry."""


def active(effects: Iterable[Effect], plan: RunPlan) -> list[Effect]:
    """The effects of a registry that are on for a plan, in the registry's order."""
    return [e for e in effects if e.on(plan)]


def compose(parts: Iterable[tuple[str, Mapping[str, Any]]]) -> dict:
    """The (owner, mapping) parts merged into one: nested mappings merge key by key; a
    value two owners both give is a RegistryError naming the key and both owners."""
    out: dict = {}
    owners: dict[tuple[str, ...], str] = {}
    for owner, part in parts:
        _merge(out, part, owner, (), owners)
    return out


def _merge(into: dict, part: Mapping[str, Any], owner: str, where: tuple[str, ...], owners: dict) -> None:
    for key, value in part.items():
        path = (*where, key)
        if isinstance(value, Mapping) and isinstance(into.get(key), dict):
            _merge(into[key], value, owner, path, owners)
        elif key in into:
            first = next(owners[path[:i]] for i in range(len(path), 0, -1) if path[:i] in owners)
            raise RegistryError(f"{'.'.join(path)} is given by both {first!r} and {owner!r}")
        else:
            into[key] = _copy(value)
            owners[path] = owner


def _copy(value: Any) -> Any:
    """A mapping as a fresh dict (nested ones too), so that merging never edits an effect's own."""
    return {k: _copy(v) for k, v in value.items()} if isinstance(value, Mapping) else value


def context(effects: Iterable[Effect], plan: RunPlan, common: Mapping[str, Any] | None = None) -> dict:
    """The template keys of the effects that are on, over the engine's common ones."""
    return compose([("common", common or {}), *((e.name, e.context(plan)) for e in active(effects, plan))])


def mappings(effects: Iterable[Effect], plan: RunPlan, common: Mapping[str, Any] | None = None) -> dict:
    """The sidecar's `mappings`: the engine's common notes and each active effect's."""
    return compose([("common", common or {}), *((e.name, e.mapping(plan)) for e in active(effects, plan))])


def columns(effects: Iterable[Effect], plan: RunPlan) -> list[Column]:
    """The columns the active effects provide, in the registry's order."""
    return [c for e in active(effects, plan) for c in e.columns]


def columns_doc(effects: Iterable[Effect], plan: RunPlan) -> dict[str, str]:
    """{column: where it comes from} of the active effects' columns."""
    out: dict[str, str] = {}
    for e in active(effects, plan):
        for c in e.columns:
            if c.name in out:
                raise RegistryError(f"column {c.name} is given by two effects (the second: {e.name!r})")
            out[c.name] = c.describe(plan)
    return out
