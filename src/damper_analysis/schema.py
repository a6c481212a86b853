"""The scene's JSON schema (workflow/schemas/scene.schema.json), generated from the types
in scene.py so the two cannot drift; `python -m damper_analysis.schema` rewrites it."""

from __future__ import annotations

import json
import sys

from .materials import REPO_ROOT
from .scene import Scene

SCHEMA_PATH = REPO_ROOT / "workflow" / "schemas" / "scene.schema.json"


def scene_json_schema() -> dict:
    """JSON schema of a scene file; a material may be given by library name or explicitly."""
    schema = Scene.model_json_schema()
    for model, key in (("Container", "wall_material"), ("ParticleGroup", "material")):
        prop = schema["$defs"][model]["properties"][key]
        schema["$defs"][model]["properties"][key] = {
            "anyOf": [{"type": "string", "description": "a name in config/materials.yaml"}, prop]
        }
    schema["title"] = "damper_analysis scene"
    return schema


def schema_text() -> str:
    return json.dumps(scene_json_schema(), indent=2, sort_keys=True) + "\n"


if __name__ == "__main__":
    SCHEMA_PATH.parent.mkdir(parents=True, exist_ok=True)
    SCHEMA_PATH.write_text(schema_text())
    sys.stdout.write(f"wrote {SCHEMA_PATH}\n")
