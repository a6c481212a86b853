"""The one override function: a scene (or a layer of overrides) with overrides merged in.

Used by `load_scene` (the CLI's `--set`, every run), the case tables' layers (config,
study, case, grid point, seed, calibration: `studies.tables.compose`) and so the pipeline.
Rules:

- a dotted key `particles.count` is the nested `{particles: {count: ...}}`;
- a key part that is a whole number indexes a list: `particles.groups.0.count = 5` sets
  `count` of the first group (an index beyond the list is an error naming the key and
  the list's length; an index where the scene has no list is an error too);
- nested mappings merge key by key, the later value winning; any other value replaces;
- None removes the key. When layers are combined before they meet the scene
  (`keep_removals=True`) the None is kept, so that it still removes the key when the
  combined layer is applied.
"""

from __future__ import annotations

from typing import Any


class OverrideError(ValueError):
    """An override that cannot be applied; the message names the key."""


# A dotted key deeper than this is refused (a 3,000-part `--set a.a.a...` ran out of
# Python's recursion); a scene nests 4 deep (model/yamlio.py MAX_DEPTH holds for files).
MAX_KEY_DEPTH = 64


def _index(key: Any) -> int | None:
    if isinstance(key, bool):
        return None
    if isinstance(key, int):
        return key
    if isinstance(key, str) and key.isdigit():
        return int(key)
    return None


def _head(key: Any) -> Any:
    return key.split(".", 1)[0] if isinstance(key, str) else key


def _is_indexing(value: Any) -> bool:
    return isinstance(value, dict) and bool(value) and all(_index(_head(k)) is not None for k in value)


def override(base: Any, extra: dict, *, keep_removals: bool = False, where: str = "") -> Any:
    """`base` (a mapping, or a list indexed by whole-number keys) with `extra` merged in
    by the rules of the module docstring; neither argument is modified."""
    if isinstance(base, list):
        return _override_list(base, extra, keep_removals, where)
    out = dict(base or {})
    for key, value in extra.items():
        depth = (where.count(".") + 1 if where else 0) + (key.count(".") + 1 if isinstance(key, str) else 1)
        if depth > MAX_KEY_DEPTH:
            raise OverrideError(f"override {str(key)[:40]}...: {depth} levels deep, at most {MAX_KEY_DEPTH}")
        if isinstance(key, str) and "." in key:
            head, rest = key.split(".", 1)
            key, value = head, {rest: value}
        path = f"{where}.{key}" if where else str(key)
        current = out.get(key)
        if value is None:
            if keep_removals:
                out[key] = None
            else:
                out.pop(key, None)
        elif isinstance(value, dict) and isinstance(current, (dict, list)):
            out[key] = override(current, value, keep_removals=keep_removals, where=path)
        elif isinstance(value, dict):
            if _is_indexing(value) and not keep_removals:
                raise OverrideError(
                    f"override {path}.{_head(next(iter(value)))}: {path} is not a list here, so it takes no index"
                    + (" (it is absent)" if current is None else f" (it is {current!r})")
                )
            out[key] = override({}, value, keep_removals=keep_removals, where=path)
        else:
            out[key] = value
    return out


def _override_list(base: list, extra: dict, keep_removals: bool, where: str) -> list:
    out = list(base)
    for key, value in extra.items():
        if isinstance(key, str) and "." in key:
            head, rest = key.split(".", 1)
            key, value = head, {rest: value}
        i = _index(key)
        if i is None:
            raise OverrideError(f"override {where}.{key}: {where} is a list; give an index 0 ... {len(out) - 1}")
        if i >= len(out):
            raise OverrideError(f"override {where}.{i}: {where} has {len(out)} entries (indices 0 ... {len(out) - 1})")
        if value is None:
            raise OverrideError(f"override {where}.{i}: a list entry cannot be removed (give the whole list instead)")
        if isinstance(value, dict) and isinstance(out[i], (dict, list)):
            out[i] = override(out[i], value, keep_removals=keep_removals, where=f"{where}.{i}")
        else:
            out[i] = value
    return out
