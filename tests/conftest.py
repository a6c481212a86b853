"""Shared fixtures: paths to the example scenes, and a loader with overrides."""

from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "config" / "scenes"


@pytest.fixture
def scene_data():
    """The raw YAML of an example scene, as a mutable dict."""

    def load(name: str) -> dict:
        return yaml.safe_load((SCENES / f"{name}.yaml").read_text())

    return load
