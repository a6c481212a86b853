"""Jinja rendering of engine inputs: StrictUndefined, so a missing value is an error.

Templates live in templates/<engine>/; one include or macro per effect, so an effect that is
off leaves no command in the deck.

Nothing a scene says may become a command. Every `{{ value }}` passes `_finalize`: a
string with a line break or another control character, a non-finite number or a value
that is not a plain number or string is refused (RenderError), so no value can end the
line it is written on. Text in a comment goes through the `comment` filter, which turns
it into one line that cannot continue into the next (LIGGGHTS joins a line ending in `&`
with the next one) and cannot close a quote; names are restricted further by the scene
model (damper_analysis.model.names.NAME_PATTERN).
"""

from __future__ import annotations

import math
import unicodedata
from functools import lru_cache
from pathlib import Path

import jinja2

from damper_analysis.model.files import write_text
from damper_analysis.model.packaged import templates_path


class RenderError(ValueError):
    """A template needed a value the scene does not provide, or a value that cannot be
    written into an engine input."""


class CommentText(str):
    """Text made safe for a comment by the `comment` filter."""


def _is_break(ch: str) -> bool:
    # control (Cc), format (Cf), line and paragraph separators (Zl, Zp): anything a reader
    # could take as the end of a line or that a terminal would interpret
    return unicodedata.category(ch) in ("Cc", "Cf", "Zl", "Zp", "Cs")


def comment_text(value: object, limit: int = 200) -> CommentText:
    """`value` as text for a comment line: one line, printable, no `&` (LIGGGHTS'
    continuation), no quotes or backslashes, at most `limit` characters."""
    text = "".join(" " if _is_break(ch) else ch for ch in str(value))
    text = text.replace("&", "+").replace('"', "'").replace("\\", "/")
    text = " ".join(text.split())
    if len(text) > limit:
        text = text[: limit - 3] + "..."
    return CommentText(text)


def _finalize(value: object) -> object:
    """Every interpolated value: plain numbers and one-line strings only."""
    if isinstance(value, (CommentText, jinja2.Undefined)) or value is None:
        return value  # an `x if c` without else is a plain Undefined: it renders as ""
    if isinstance(value, bool):
        return value
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            raise RenderError(f"a non-finite number ({value!r}) cannot be written into an engine input")
        return value
    if isinstance(value, str):
        bad = next((ch for ch in value if _is_break(ch)), None)
        if bad is not None:
            raise RenderError(
                f"the text {value[:60]!r} holds the control character {bad!r} and cannot be written into an "
                "engine input"
            )
        return value
    raise RenderError(f"a {type(value).__name__} ({value!r:.60}) cannot be written into an engine input")


@lru_cache(maxsize=4)
def environment(engine: str) -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(templates_path(engine)),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
        finalize=_finalize,
    )
    env.filters["comment"] = comment_text
    return env


def render_template(engine: str, name: str, context: dict) -> str:
    """Render templates/<engine>/<name> with context; a missing variable raises RenderError."""
    try:
        return environment(engine).get_template(name).render(**context)
    except jinja2.UndefinedError as err:
        raise RenderError(
            f"template {engine}/{name}: {err.message} (the scene or adapter does not provide it)"
        ) from None
    except RenderError as err:
        raise RenderError(f"template {engine}/{name}: {err}") from None


def write_rendered(engine: str, name: str, context: dict, path: Path) -> Path:
    write_text(path, render_template(engine, name, context))
    return path
