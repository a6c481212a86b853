"""Reading the package's YAML inputs (scenes, material libraries, study tables, `--set`
values) strictly: a key given twice in one mapping is an error (PyYAML would keep the last
silently), and a syntax error, a file that is not UTF-8 text or one that cannot be read
is reported with the file's name and the line, never as a traceback.

Resource limits, checked before anything is built from a file: at most MAX_BYTES read (a
never-ending file, /dev/zero, is refused after them), nesting at most MAX_DEPTH deep, at
most MAX_ALIAS_NODES nodes added by aliases (a 1 kB "billion laughs" file of nested
aliases expands to 10^9 nodes in whatever walks the data: refused from its node graph,
which is small), no alias of a node inside itself, integers of at most MAX_INT_DIGITS
digits (Python refuses to convert more than 4300).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, NoReturn

import yaml


class YamlError(ValueError):
    """A YAML input that cannot be read; the message names the file and the line."""


MAX_BYTES = 32 * 2**20  # the largest scene in use, 100,000 explicit positions, is ~4 MB
MAX_DEPTH = 64  # a scene nests 4 deep, a study 6
MAX_ALIAS_NODES = 100_000  # what aliases may add (a positions list shared a few times)
MAX_INT_DIGITS = 100
INT_TAG = "tag:yaml.org,2002:int"


class StrictSafeLoader(yaml.SafeLoader):
    """yaml.SafeLoader that refuses a key repeated within one mapping, and a document over
    the resource limits (checked on its node graph, before any object is built)."""

    def get_single_data(self) -> Any:
        node = self.get_single_node()
        if node is None:
            return None
        check_limits(node)
        return self.construct_document(node)


class LimitError(yaml.YAMLError):
    def __init__(self, problem: str, mark: yaml.Mark | None):
        self.problem, self.problem_mark = problem, mark
        super().__init__(problem)


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return []


def check_limits(root: yaml.Node) -> None:
    """LimitError at the first node over a limit: too deep, an integer too long, an alias
    of a node inside itself, or aliases that expand the document past MAX_ALIAS_NODES.
    An alias is the anchored node itself (PyYAML's composer shares it), so the expanded
    size is counted once per distinct node."""
    size: dict[int, int] = {}
    visiting: set[int] = set()
    stack: list[tuple[yaml.Node, int, bool]] = [(root, 0, False)]
    while stack:
        node, depth, leaving = stack.pop()
        key = id(node)
        if leaving:
            visiting.discard(key)
            size[key] = 1 + sum(size[id(c)] for c in _children(node))
            continue
        if key in size:
            continue
        if key in visiting:
            raise LimitError("an alias of a node inside itself (a recursive structure)", node.start_mark)
        if depth > MAX_DEPTH:
            raise LimitError(f"nested deeper than {MAX_DEPTH} levels", node.start_mark)
        if node.tag == INT_TAG and len(str(node.value)) > MAX_INT_DIGITS:
            raise LimitError(
                f"an integer of {len(str(node.value))} characters (at most {MAX_INT_DIGITS})", node.start_mark
            )
        visiting.add(key)
        stack.append((node, depth, True))
        stack.extend((c, depth + 1, False) for c in _children(node))
    added = size[id(root)] - len(size)
    if added > MAX_ALIAS_NODES:
        raise LimitError(
            f"aliases expand the document by {added:,} nodes (at most {MAX_ALIAS_NODES:,}): an alias bomb", None
        )


MERGE_TAG = "tag:yaml.org,2002:merge"


def _construct_mapping(loader: StrictSafeLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    # The mapping's own keys, each once; a key merged in (<<: *anchor) may be given again
    # here, which overrides it (YAML's merge), so the check comes before the merge.
    seen: dict[Any, yaml.Node] = {}
    for key_node, _ in node.value:
        if key_node.tag == MERGE_TAG:
            continue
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
    loader.flatten_mapping(node)  # then the merge keys, as SafeLoader does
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
    """The data of a YAML text; YamlError naming `source` and the line if it is not valid
    or over the limits."""
    try:
        return yaml.load(text, Loader=StrictSafeLoader)
    except LimitError as err:
        where = f" at {_where(err)}" if err.problem_mark is not None else ""
        raise YamlError(f"{source}: refused{where}: {err.problem}") from None
    except yaml.YAMLError as err:
        raise YamlError(f"{source}: invalid YAML at {_where(err)}: {_problem(err)}") from None
    except RecursionError:  # nested deeper than PyYAML's recursive composer can go
        raise YamlError(f"{source}: refused: nested deeper than {MAX_DEPTH} levels") from None
    except ValueError as err:  # a value PyYAML's constructors cannot convert
        raise YamlError(f"{source}: invalid value: {err}") from None


def load_yaml(path: str | Path, what: str = "file") -> Any:
    """The data of a YAML file (`what` names it in messages: 'scene', 'study file', ...)."""
    path = Path(path)
    chunks: list[bytes] = []
    size = 0
    try:
        with open(path, "rb") as f:
            while size <= MAX_BYTES and (chunk := f.read(2**20)):  # a never-ending file (/dev/zero) stops
                chunks.append(chunk)
                size += len(chunk)
    except OSError as err:
        raise YamlError(f"cannot read {what} {path}: {err.strerror}") from None
    if size > MAX_BYTES:
        raise YamlError(f"{what} {path}: larger than {MAX_BYTES // 2**20} MiB (refused unread)")
    raw = b"".join(chunks)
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
