"""The one rule for every name the package turns into a file name or a line of an engine's
input: scene and material names, study, case, hypothesis-set and stability-case names.

A name is one path component that no shell, deck or script reads as anything else: 1 to
64 characters from `A-Z a-z 0-9 _ . + - @`, starting with a letter or a digit. So no `/`,
no `..`, no leading dot (a hidden file, `.` or `..`), no space, quote, newline or `#`. A
name the package makes itself from values (a grid point's case name, e.g.
`contact_friction_particle_particle0p2_contact_friction_particle_wall0p5`) may be as long
as a file name may (255).
"""

from __future__ import annotations

import re
from typing import Annotated, Any

from pydantic import AfterValidator

NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.+@-]{0,63}$"
ALLOWED = "letters, digits and _ . + - @ (1 to 64, starting with a letter or digit)"
LONGEST, LONGEST_MADE = 64, 255  # a given name; a name made from values (a file name's limit)
_CHARS = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+@-]*$")


def name_problem(value: Any, longest: int = LONGEST) -> str | None:
    """Why value is not a name of at most `longest` characters, or None."""
    if not isinstance(value, str):
        return f"{value!r} is not text"
    if "/" in value or "\\" in value:
        return f"{value!r} holds a path separator"
    if value.startswith("."):
        return f"{value!r} starts with a dot"
    if not value:
        return "the name is empty"
    if not _CHARS.fullmatch(value):
        return f"{value!r} holds a character outside the allowed set"
    if len(value) > longest:
        return f"{value[:20]!r}... is {len(value)} characters long (at most {longest})"
    return None


def check_name(value: Any, field: str, error: type[Exception] = ValueError, longest: int = LONGEST) -> str:
    """value if it is a name; else `error` (the caller's class) naming the field, the value
    and the rule."""
    problem = name_problem(value, longest)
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
