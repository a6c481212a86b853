"""A setting started from a seed's bed (studies/accuracy_deterministic.py bed_scene): the
case's resolved scene (with the setting's overrides), the bed's positions at rest, no
settling, rows at the same times for every step."""

from pathlib import Path

import numpy as np
import yaml

from damper_analysis.model.scene import dump_scene, load_scene
from damper_analysis.studies.accuracy_deterministic import bed_scene
from damper_analysis.studies.job import logged
from damper_analysis.studies.tables import compose

sm = snakemake
p = sm.params
with logged(sm):
    bed = yaml.safe_load(open(sm.input.bed))
    scene = load_scene(sm.input.scene, compose(p.overrides))
    out = bed_scene(scene, np.array(bed["positions"]), float(p.duration), float(p.output_interval))
    dump_scene(out, Path(sm.output[0]))
    print(f"{sm.output[0]}: dt {out.numerics.timestep:.6e} s, {len(bed['positions'])} spheres from {sm.input.bed}")
