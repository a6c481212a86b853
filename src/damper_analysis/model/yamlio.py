"""Reading the package's YAML inputs (scenes, material libraries, study tables, `--set`
values) strictly: a key given twice in one mapping is an error (PyYAML would keep the last
silently), and a syntax error, a file that is not UTF-8 text or one that cannot be read
is reported with the file's name and the line, never as a traceback.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, NoReturn

import yaml


class YamlError(ValueError):
    """A YAML input that cannot be read; the message names the file and the line."""


class StrictSafeLoader(yaml.SafeLoader):
    """yaml.SafeLoader that refuses a key repeated within one mapping."""


def _construct_mapping(loader: StrictSafeLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    loader.flatten_mapping(node)  # merge keys (<<) first, as SafeLoader does
    seen: dict[Any, yaml.Node] = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            first = seen.get(key)
        except TypeError:  # an unhashable key: SafeLoader refuses it below
            continue
        if first is not None:
            raise yaml.constructor.ConstructorError(
                None,
                None,
                f"key {key!r} given twice (first at line {first.start_mark.line + 1})",
                key_node.start_mark,
            )
        seen[key] = key_node
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


StrictSafeLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def _where(err: yaml.YAMLError) -> str:
    mark = getattr(err, "problem_mark", None) or getattr(err, "context_mark", None)
    return f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else "unknown line"


def _problem(err: yaml.YAMLError) -> str:
    parts = [getattr(err, "context", None), getattr(err, "problem", None)]
    text = "; ".join(p for p in parts if p) or str(err).splitlines()[0]
    return text


def parse_yaml(text: str, source: str) -> Any:
    """The data of a YAML text; YamlError naming `source` and the line if it is not valid."""
    try:
        return yaml.load(text, Loader=StrictSafeLoader)
    except yaml.YAMLError as err:
        raise YamlError(f"{source}: invalid YAML at {_where(err)}: {_problem(err)}") from None


def load_yaml(path: str | Path, what: str = "file") -> Any:
    """The data of a YAML file (`what` names it in messages: 'scene', 'study file', ...)."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as err:
        raise YamlError(f"cannot read {what} {path}: {err.strerror}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        line = raw[: err.start].count(b"\n") + 1
        column = err.start - (raw.rfind(b"\n", 0, err.start) + 1) + 1
        raise YamlError(
            f"{what} {path}: not UTF-8 text (byte 0x{raw[err.start]:02x} at line {line}, column {column})"
        ) from None
    return parse_yaml(text, f"{what} {path}")


def load_mapping(path: str | Path, what: str, error: type[Exception], prefix: str = "") -> dict:
    """The top-level mapping of a YAML file (scene, study table, forced study): a file that
    cannot be read or parsed, or whose top level is not a mapping, raises `error` (the
    caller's own error class) with the message naming the file; `prefix` starts the
    not-a-mapping message (default: `what` and the path)."""
    path = Path(path)
    try:
        data = load_yaml(path, what)
    except YamlError as err:
        _raise(error, str(err))
    if not isinstance(data, dict):
        _raise(error, f"{prefix or f'{what} {path}'}: the top level must be a mapping")
    return data


def _raise(error: type[Exception], message: str) -> NoReturn:
    raise error(message) from None
