"""One packing seed's bed: settled once by the reference at the converged setting, pushed
apart by the little it overlaps (studies/accuracy_deterministic.py bed_positions)."""

import yaml

from damper_analysis.model.scene import load_scene
from damper_analysis.studies.accuracy_deterministic import bed_positions
from damper_analysis.studies.job import logged

sm = snakemake
with logged(sm):
    pos, moved = bed_positions(load_scene(sm.input.scene))
    with open(sm.output[0], "w") as f:
        yaml.safe_dump({"settled_from": str(sm.input.scene), "largest_move_m": moved, "positions": pos.tolist()}, f)
    print(f"{len(pos)} spheres settled; the separation moved one by at most {moved:.3g} m")
