"""What a calibration of several unknowns declares: one YAML file (config/calibration/),
read by the strict loader and validated by `CalibrationSpec` (studies/protocol.py) before
any run: a key it does not know, a wrong type or a value out of range is an error naming
the field.

- `parameters`: each an unknown given by a scene key (or several keys that take one value,
  e.g. both restitutions), with bounds and a prior (uniform, or a normal truncated to the
  bounds) and the nominal value it is held at if the screening drops it; `per: study` (or
  `material`) makes one unknown per study (or per particle material) of the targets;
- `targets`: Table 2 cases (`table`: a study file, its `columns` - the paper's simulated
  and/or measured decay times, each calibrated on its own from the same runs - the decay
  `measure`, the reading error of a printed value) and/or measured traces (`traces`: a
  scene and the rig's CSV, `features` read from both alike);
- `models`: the model choices (e.g. the tangential law), each calibrated on its own runs;
- `method`: the engine, the packing seeds of every design point, the screening, the
  design, the refinement rounds, the MCMC and the budget of runs.

SI units: bounds in the scene key's units; times in s.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from damper_analysis.model.names import Name
from damper_analysis.studies.protocol import Spec, load_spec, validate_spec
from damper_analysis.studies.tables import StudyError

Number = Annotated[float, Field(allow_inf_nan=False)]
Count = Annotated[int, Field(ge=0)]
FEATURE = re.compile(r"^(crossing|fit)@(0?\.\d+|1e-\d+)$|^(amplitude|phase)$")
SpecError = StudyError  # a calibration file that cannot be used (the message names the field)


class Parameter(Spec):
    """One unknown (or one per study / material with `per`)."""

    key: str | list[str] = Field(description="dotted scene key(s) the one value sets")
    name: str | None = Field(None, description="its name in tables (default: the key)")
    bounds: list[Number] = Field(min_length=2, max_length=2, description="[low, high] in the key's units")
    prior: Literal["uniform", "normal"] = "uniform"
    mean: Number | None = None
    sd: Number | None = Field(None, gt=0)
    nominal: Number | None = Field(
        None, description="value held if the screening drops it (default: the prior's centre)"
    )
    per: Literal["study", "material"] | None = Field(
        None, description="one unknown per study or material of the targets"
    )
    why: str = Field("", description="why the bounds are plausible (an assumption)")

    @property
    def keys(self) -> list[str]:
        return [self.key] if isinstance(self.key, str) else list(self.key)

    @property
    def label(self) -> str:
        return self.name or self.keys[0]

    @model_validator(mode="after")
    def _check(self) -> Parameter:
        lo, hi = self.bounds
        if not lo < hi:
            raise ValueError(f"bounds {list(self.bounds)}: need low < high")
        if self.prior == "normal" and (self.mean is None or self.sd is None):
            raise ValueError("a normal prior needs mean and sd")
        if self.prior == "uniform" and (self.mean is not None or self.sd is not None):
            raise ValueError("mean and sd belong to a normal prior; this one is uniform")
        if self.nominal is not None and not lo <= self.nominal <= hi:
            raise ValueError(f"nominal {self.nominal} lies outside the bounds {list(self.bounds)}")
        if not self.keys or any(not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z0-9_]+)*", k) for k in self.keys):
            raise ValueError(f"key {self.key!r}: each must be a dotted scene key such as container.damper")
        return self


class Table(Spec):
    """Table 2 (or any study file's paper values) as targets."""

    file: str = Field(description="a study file (relative to this file), e.g. ../studies/paper.yaml")
    columns: list[Literal["simulated", "measured"]] = Field(min_length=1)
    cases: list[str] | None = Field(None, description="study/case keys (default: every case with paper values)")
    drop: list[str] = Field(default_factory=list, description="study/case keys left out, each with its reason in `why`")
    why: str = ""
    measure: Literal["crossing", "fit"] = "fit"
    threshold: Number = Field(0.05, gt=0, lt=1)
    reading_error: Number = Field(ge=0, description="s, sd of a printed value's reading error (e.g. rounding)")
    duration_factor: Number = Field(1.6, ge=1, description="runs last this x the case's largest paper value")


class Trace(Spec):
    """A measured trace as targets: the scene that models the rig and its features."""

    name: Name
    scene: str
    measured: str = Field(description="the rig's CSV (results/measured.py): t and x or a, units in brackets")
    overrides: dict = Field(default_factory=dict)
    features: list[str] = Field(
        min_length=1, description="crossing@Q, fit@Q (decay to Q x the release), amplitude, phase"
    )
    reading_error: Number = Field(0.0, ge=0, description="sd of a feature's reading error, relative (log scale)")
    predict_only: bool = Field(False, description="not fitted: only its posterior predictive is scored")

    @field_validator("features")
    @classmethod
    def _features(cls, v: list[str]) -> list[str]:
        for f in v:
            if not FEATURE.match(f):
                raise ValueError(f"feature {f!r}; allowed: crossing@Q, fit@Q (0 < Q < 1), amplitude, phase")
        return v


class Targets(Spec):
    table: Table | None = None
    traces: list[Trace] = Field(default_factory=list)

    @model_validator(mode="after")
    def _some(self) -> Targets:
        if self.table is None and not self.traces:
            raise ValueError("give a `table`, `traces` or both")
        return self


class Screening(Spec):
    trajectories: int = Field(ge=2)
    levels: int = Field(4, ge=2)
    threshold: Number = Field(3.0, gt=0, description="keep an unknown whose mu* reaches this x its noise floor")
    seed: int = 0


class Design(Spec):
    points: int = Field(ge=3)
    seed: int = 0


class Refinement(Spec):
    rounds: int = Field(0, ge=0)
    points: int = Field(4, ge=1)


class Mcmc(Spec):
    walkers: int = Field(32, ge=4)
    steps: int = Field(4000, ge=100)
    burn: int = Field(1000, ge=0)
    thin: int = Field(10, ge=1)
    seed: int = 0


class Method(Spec):
    engine: str = "reference"
    seeds: list[int] = Field(
        min_length=2, description="packing seeds of every design point (their spread is the noise)"
    )
    screening: Screening | None = None
    design: Design
    refinement: Refinement = Refinement()
    mcmc: Mcmc = Mcmc()
    level: Number = Field(0.9, gt=0, lt=1, description="of every credible and predictive interval")
    loo: bool = True
    budget_runs: int = Field(ge=1, description="refuse a plan of more runs than this")

    @field_validator("seeds")
    @classmethod
    def _distinct(cls, v: list[int]) -> list[int]:
        if len(set(v)) != len(v):
            raise ValueError(f"seeds {v}: a seed is given twice")
        return v


class CalibrationSpec(Spec):
    name: Name
    description: str = ""
    assumptions: dict[str, str] = Field(default_factory=dict)
    overrides: dict = Field(default_factory=dict, description="every run (e.g. the pipeline's numerics)")
    models: dict[Name, dict] = Field(default_factory=lambda: {"default": {}}, description="model choice -> overrides")
    parameters: list[Parameter] = Field(min_length=1)
    targets: Targets
    method: Method

    @model_validator(mode="after")
    def _names(self) -> CalibrationSpec:
        labels = [p.label for p in self.parameters]
        if len(set(labels)) != len(labels):
            raise ValueError(f"parameters: names {labels} repeat; give `name:` to tell them apart")
        return self


def spec_from_dict(data: dict, source: str = "<dict>") -> CalibrationSpec:
    """A calibration file's data, validated (a StudyError naming each bad field)."""
    return validate_spec(data, CalibrationSpec, source, "calibration file")


def load_calibration(path: str | Path) -> CalibrationSpec:
    """A calibration file read by the strict loader and validated."""
    return load_spec(path, CalibrationSpec, "calibration file")


def reading_sd_log(reading_error: float, value: float) -> float:
    """A printed time's reading error as an sd of its log (delta method: sd / value)."""
    return reading_error / value if value > 0 else math.inf
