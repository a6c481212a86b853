"""One model choice of a calibration file (damper_analysis.studies.joint_calibration): its
rounds (the first round's run folders made by the pipeline are read, the later rounds run
here), the posterior, predictive and leave-one-out tables, the corner and predictive figures."""

from pathlib import Path

from damper_analysis.studies.job import logged
from damper_analysis.studies.joint_calibration import calibrate_jointly, load_study, write_figures

sm = snakemake
with logged(sm):
    study = load_study(sm.input.spec)
    model = sm.wildcards.model
    root = Path(sm.output.record).parent.parent  # results/joint_calibration/<name>
    result = calibrate_jointly(study.problem(model, root), root / model)
    for figure in write_figures(result, root / model):
        print(f"figure: {figure}")
