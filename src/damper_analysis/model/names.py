"""The one rule for every name the package turns into a file name or a line of an engine's
input: scene and material names, study, case, hypothesis-set and stability-case names.

A name is one path component that no shell, deck or script reads as anything else: 1 to
64 characters from `A-Z a-z 0-9 _ . + - @`, starting with a letter or a digit. So no `/`,
no `..`, no leading dot (a hidden file, `.` or `..`), no space, quote, newline or `#`.
"""

from __future__ import annotations

import re
from typing import Annotated, Any

from pydantic import AfterValidator

NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.+@-]{0,63}$"
ALLOWED = "letters, digits and _ . + - @ (1 to 64, starting with a letter or digit)"
_NAME = re.compile(NAME_PATTERN)


def name_problem(value: Any) -> str | None:
    """Why value is not a name, or None."""
    if not isinstance(value, str):
        return f"{value!r} is not text"
    if _NAME.fullmatch(value):
        return None
    if "/" in value or "\\" in value:
        return f"{value!r} holds a path separator"
    if value.startswith("."):
        return f"{value!r} starts with a dot"
    if not value:
        return "the name is empty"
    if len(value) > 64:
        return f"{value[:20]!r}... is {len(value)} characters long"
    return f"{value!r} holds a character outside the allowed set"


def check_name(value: Any, field: str, error: type[Exception] = ValueError) -> str:
    """value if it is a name; else `error` (the caller's class) naming the field, the value
    and the rule."""
    problem = name_problem(value)
    if problem:
        raise error(f"{field}: {problem}; a name becomes a file name: use {ALLOWED}")
    return value


def _as_name(value: str) -> str:
    problem = name_problem(value)
    if problem:
        raise ValueError(f"{problem}; a name becomes a file name: use {ALLOWED}")
    return value


# The rule as a field type of a pydantic model (a study file's set or case names):
# pydantic's error then names the field and the file's loader the file.
Name = Annotated[str, AfterValidator(_as_name)]
