"""The pipeline's cross-checks of its config (config/config.yaml) beyond what the schema
(workflow/schemas/config.schema.yaml) can say: names that must refer to each other.
Called by workflow/rules/common.smk at planning time, so a config that cannot work is
refused before any job starts; tested on their own (tests/test_pipeline_config.py)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from damper_analysis.engines import ENGINES
from damper_analysis.studies.tables import Study


class PipelineConfigError(ValueError):
    """A config whose parts do not fit together; the message names the key and the value."""


def check_engine_names(config: Mapping[str, Any]) -> None:
    """Every engine the config names is a registered one (engines.ENGINES): in `engines`,
    `accuracy.engines`, the keys of `engine_seeds`, `engine_options` and
    `crosscheck.known_differences`,
    `calibration.engine` and `crosscheck.reference`."""
    cal, cross = config.get("calibration") or {}, config.get("crosscheck") or {}
    named = [(f"engines[{i}]", e) for i, e in enumerate(config.get("engines") or [])]
    named += [(f"accuracy.engines[{i}]", e) for i, e in enumerate((config.get("accuracy") or {}).get("engines") or [])]
    for key, block in (
        ("engine_seeds", config.get("engine_seeds")),
        ("engine_options", config.get("engine_options")),
        ("crosscheck.known_differences", cross.get("known_differences")),
    ):
        named += [(f"{key}.{e}", e) for e in block or {}]
    named += [("calibration.engine", cal["engine"])] if cal.get("engine") else []
    named += [("crosscheck.reference", cross["reference"])] if cross.get("reference") else []
    for key, engine in named:
        if engine not in ENGINES:
            raise PipelineConfigError(f"{key}: {engine!r} is not an engine; allowed: {', '.join(ENGINES)}")


def check_engines(config: Mapping[str, Any], engines: list[str]) -> None:
    """The cross-check reference and the calibration engine must be among the engines run."""
    reference = config["crosscheck"]["reference"]
    if reference not in engines:
        raise PipelineConfigError(f"crosscheck.reference {reference!r} must be one of the engines {engines}")
    cal = config.get("calibration") or {}
    if cal.get("enabled") and cal["engine"] not in engines:
        raise PipelineConfigError(f"calibration.engine {cal['engine']!r} must be one of the engines {engines}")


def check_calibration(config: Mapping[str, Any]) -> None:
    """The calibrated parameter must not also be set by `overrides` (the fit would be overridden)."""
    cal = config.get("calibration") or {}
    if cal.get("enabled") and cal["parameter"] in (config.get("overrides") or {}):
        raise PipelineConfigError(
            f"calibration.parameter {cal['parameter']} is also in `overrides`; the fit would be overridden"
        )


def check_accuracy(config: Mapping[str, Any], studies: Mapping[str, Study], accuracy: Mapping[str, Study]) -> None:
    """The accuracy study's names: none shared with the paper's studies, and
    accuracy.converged / paper_case / default_case and engine_cases naming its study/case
    pairs (an engine's cases must hold the converged one)."""
    for name in sorted(set(studies) & set(accuracy)):
        raise PipelineConfigError(f"study {name!r} is both in `studies` and in accuracy.study; rename one")
    acc = config.get("accuracy") or {}
    known = [f"{s}/{c}" for s, st in accuracy.items() for c in st.cases]
    for key in ("converged", "paper_case", "default_case"):
        value = acc.get(key)
        if accuracy and value and value not in known:
            raise PipelineConfigError(
                f"accuracy.{key}: {value!r} is not a study/case of {acc['study']}; it has: {', '.join(known)}"
            )
    for engine, cases in (acc.get("engine_cases") or {}).items():
        for value in cases:
            if accuracy and value not in known:
                raise PipelineConfigError(
                    f"accuracy.engine_cases.{engine}: {value!r} is not a study/case of {acc['study']}; "
                    f"it has: {', '.join(known)}"
                )
        if acc.get("converged") and acc["converged"] not in cases:
            raise PipelineConfigError(
                f"accuracy.engine_cases.{engine} leaves out the converged setting {acc['converged']!r}, "
                "which every error is measured against"
            )


def check_config(
    config: Mapping[str, Any], engines: list[str], studies: Mapping[str, Study], accuracy: Mapping[str, Study]
) -> None:
    """Every cross-check; raises PipelineConfigError naming the first problem."""
    check_engine_names(config)
    check_engines(config, engines)
    check_calibration(config)
    check_accuracy(config, studies, accuracy)
