"""The material library: elastic constants and density of particles and walls.

The library is `config/materials.yaml` (the paper's Table 1), shipped with the package; a
scene may name another library file (`material_library:`), or the CLI (`--materials`).
A library is never looked up from where a scene lies. The shear modulus is always
derived from E and nu for an isotropic solid, G = E / (2 (1 + nu)); the paper's printed G
is kept only as `G_reported` (its lead value is inconsistent with E and nu).
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path
from typing import Annotated, Any, get_args

from pydantic import BaseModel, ConfigDict, Field, ValidationError, ValidationInfo, field_validator

from damper_analysis.model.names import ALLOWED, NAME_PATTERN
from damper_analysis.model.packaged import config_path
from damper_analysis.model.yamlio import load_yaml

DEFAULT_LIBRARY = config_path("materials.yaml")


Number = float  # every number of the model: finite (allow_inf_nan=False), not a boolean
Integer = int


def _mentions_bool(annotation: Any) -> bool:
    if annotation is bool:
        return True
    return any(_mentions_bool(a) for a in get_args(annotation))


def _holds_bool(value: object) -> bool:
    if isinstance(value, bool):
        return True
    return isinstance(value, (list, tuple)) and any(_holds_bool(v) for v in value)


# The magnitudes a number of the model may have, SI: 0, or 1e-30 to 1e30. Beyond them the
# derived numbers leave the floats (a subnormal 1e-310 m sphere divides by zero, a 1e300 m
# displacement's energy is inf) long before any physics means anything.
SMALLEST, LARGEST = 1e-30, 1e30


def _extreme(value: object) -> float | None:
    """A number (or one in a nested list) outside 0 or [SMALLEST, LARGEST] in magnitude."""
    if isinstance(value, (list, tuple)):
        return next((x for x in map(_extreme, value) if x is not None), None)
    if isinstance(value, str):  # PyYAML reads 1.0e300 (no exponent sign) as text; pydantic makes it a float
        try:
            value = float(value)
        except ValueError:
            return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    try:
        size = abs(float(value))
    except OverflowError:  # an int beyond any float
        return math.inf
    if not math.isfinite(size):  # inf, NaN: pydantic's own "finite number" refusal (allow_inf_nan)
        return None
    return float(value) if size != 0 and not SMALLEST <= size <= LARGEST else None


def check_raw_number(cls: type[BaseModel], value: Any, info: ValidationInfo) -> Any:
    """A `field_validator("*", mode="before")` on the raw input: YAML `true` given for a
    number is an error, not the number 1 (`count: true` would be one sphere), checked
    before pydantic's lax conversion makes it 1; and a number outside 0 or 1e-30 to 1e30
    in magnitude is an error (finite but beyond what the model computes with)."""
    assert info.field_name is not None  # a field validator is always called for a field
    if _holds_bool(value) and not _mentions_bool(cls.model_fields[info.field_name].annotation):
        raise ValueError(f"a number is expected, not the boolean {str(value).lower()}")
    bad = _extreme(value)
    if bad is not None and math.isfinite(bad):
        raise ValueError(
            f"{bad!r} is outside the magnitudes the model computes with: 0, or {SMALLEST:g} to {LARGEST:g}"
        )
    if bad is not None:
        raise ValueError(f"a number beyond {LARGEST:g} is outside the magnitudes the model computes with")
    return value


# Names reach engine inputs (deck comments, script comments, data-file titles) and file
# names: the one rule of model/names.py.
Name = Annotated[str, Field(pattern=NAME_PATTERN, description=ALLOWED)]


class LibraryError(ValueError):
    """A material library file that cannot be used; the message names the file."""


class Material(BaseModel):
    """An isotropic elastic material."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
    _raw_numbers = field_validator("*", mode="before")(check_raw_number)

    name: Name = "custom"
    E: Number = Field(gt=0, description="Young's modulus, Pa")
    nu: Number = Field(ge=0, lt=0.5, description="Poisson's ratio, [0, 0.5)")
    density: Number = Field(gt=0, description="kg/m^3")
    G_reported: Number | None = Field(default=None, gt=0, description="printed G, not used")
    source: str | None = None
    note: str | None = None

    @property
    def G(self) -> float:
        """Shear modulus of an isotropic solid, G = E / (2 (1 + nu))."""
        return self.E / (2.0 * (1.0 + self.nu))


@lru_cache(maxsize=8)
def _read_library(path: str) -> dict[str, Material]:
    raw = load_yaml(path, "material library") or {}
    if not isinstance(raw, dict):
        raise LibraryError(f"material library {path}: the top level must be a mapping of material names")
    out = {}
    for name, props in raw.items():
        if not isinstance(props, dict):
            raise LibraryError(f"material library {path}: {name!r} must be a mapping of E, nu, density")
        try:
            out[name] = Material(name=name, **props)
        except (ValidationError, TypeError) as err:
            detail = (
                "; ".join(f"{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in err.errors())
                if isinstance(err, ValidationError)
                else str(err)
            )
            raise LibraryError(f"material library {path}: material {name!r}: {detail}") from None
    return out


def library(path: Path | None = None) -> dict[str, Material]:
    """All materials of a library file (default: the package's), by name."""
    return _read_library(str(path or DEFAULT_LIBRARY))
