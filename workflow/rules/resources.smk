# Cluster resources of the engine runs and the calibration (used by run.smk,
# calibration.smk, verification.smk, stability.smk); the profiles (profiles/slurm) decide
# whether they are used.
# Slurm's --time (resource `runtime`, minutes) and --mem (`mem_mb`) of the engine runs,
# estimated from the scene by damper_analysis.resources (steps x cost per step per engine,
# memory from the particle count) and doubled with `attempt` on every retry (profiles/slurm
# sets `retries`). An entry in profiles/slurm `set-resources` replaces these estimates.
import errno

from damper_analysis.studies import calibration as calibration_lib
from damper_analysis.studies import resources as cluster_resources
from damper_analysis.model.scene import load_scene


def resolved_scene(path):
    """The resolved scene of a run. Before it exists (planning) a FileNotFoundError naming
    the input file, which Snakemake takes as 'to be determined once the input exists'."""
    if not os.path.exists(path):
        raise FileNotFoundError(errno.ENOENT, "scene not resolved yet", str(path))
    return load_scene(path)


def run_case_runtime(wildcards, input, attempt):
    scene = resolved_scene(input.scene)
    return cluster_resources.run_minutes(scene, wildcards.engine, attempt, ranks=mpi_tasks(wildcards))


def run_case_mem_mb(wildcards, input, attempt):
    scene = resolved_scene(input.scene)
    return cluster_resources.run_mem_mb(scene, wildcards.engine, attempt, ranks=mpi_tasks(wildcards))


def slurm_tasks(wildcards):
    """Slurm tasks of a run: N for an MPI run, 0 for a serial one. Grouped jobs add up
    their resources and the slurm plugin asks for tasks x cpus_per_task CPUs, so serial
    runs carry 0 (the plugin then asks for one task) and a group of n asks for n CPUs."""
    n = mpi_tasks(wildcards)
    return n if n > 1 else 0


REFERENCE_GROUP = "reference_runs"


def run_group(wildcards):
    """Runs of an in-process engine (Capabilities.in_process: the reference, serial,
    seconds to minutes each) go into group `reference_runs` when the profile bundles it
    (`group-components: {reference_runs: n}`, n > 1, as profiles/slurm does; a group of
    one is a job of its own anyway, and local runs and dry runs then plan every run as
    before). LIGGGHTS and YADE runs are never grouped (an MPI run must own its allocation)."""
    settings = getattr(workflow, "group_settings", None)
    bundled = settings is not None and settings.group_components.get(REFERENCE_GROUP, 1) > 1
    in_process = get_engine(wildcards.engine).capabilities.in_process
    return REFERENCE_GROUP if bundled and in_process else None


def calibration_scene(wildcards, input):
    """The fit case as the calibration's trials run it (cut at duration_factor x target)."""
    s = STUDIES[wildcards.study]
    overrides = fit_overrides(wildcards)
    if CAL.get("duration_factor"):
        overrides = calibration_lib.capped_duration(input.base, overrides, CAL["duration_factor"] * s.target)
    return study_tables.case_scene(input.base, overrides)


def calibration_runtime(wildcards, input, attempt):
    """All trials in one job: max_evaluations x seeds runs of the fit case."""
    trials = int(CAL["max_evaluations"]) * len(CAL["seeds"])
    return cluster_resources.run_minutes(calibration_scene(wildcards, input), CAL["engine"], attempt, runs=trials)


def calibration_mem_mb(wildcards, input, attempt):
    return cluster_resources.run_mem_mb(calibration_scene(wildcards, input), CAL["engine"], attempt)
