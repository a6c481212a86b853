# damper_analysis: the paper's particle-damper studies on every engine, cross-checked.
#   snakemake --profile profiles/default            run config/config.yaml
#   snakemake --profile profiles/default --report report.html
# Stages (workflow/rules): cases -> calibrate -> run -> metrics -> aggregate -> crosscheck
# -> report; single-contact verification beside them. No physics here: every number is
# computed by the damper_analysis package, called from workflow/scripts.
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/resources.smk"
include: "workflow/rules/cases.smk"
include: "workflow/rules/calibration.smk"
include: "workflow/rules/run.smk"
include: "workflow/rules/metrics.smk"
include: "workflow/rules/verification.smk"
include: "workflow/rules/aggregate.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/accuracy.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/hypotheses_inputs.smk"
include: "workflow/rules/hypotheses.smk"
include: "workflow/rules/forced.smk"
include: "workflow/rules/joint_calibration_inputs.smk"
include: "workflow/rules/joint_calibration.smk"


rule all:
    input:
        final_outputs(),
