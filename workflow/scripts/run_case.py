"""Run one case on one engine: render, run, parse, metrics (damper_analysis.runner).
On failure the message, naming the engine's log, goes to this rule's log and to the
terminal, and no trace is written."""
import os
import sys

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821

sm = snakemake  # noqa: F821
# Numba's threads: no more than the cores this job was given.
os.environ.setdefault("NUMBA_NUM_THREADS", str(sm.threads))
if "SLURM_JOB_ID" in os.environ and int(sm.params.options.get("mpi") or 1) > 1:
    # Inside a Slurm job the executor plugin strips the SLURM_* allocation variables that
    # OpenMPI's Slurm support reads, so `mpirun` (started by the LIGGGHTS adapter) would
    # abort; without that support it starts the ranks on the job's own node (single-node
    # MPI, the allocation's cgroup still bounds the cores).
    os.environ.setdefault("OMPI_MCA_ras", "^slurm")
    os.environ.setdefault("OMPI_MCA_plm", "^slurm")

from damper_analysis.engines import EngineError  # noqa: E402
from damper_analysis.runner import run_case  # noqa: E402
from damper_analysis.scene import SceneError  # noqa: E402

overrides = sm.params.get("overrides") or None
engine = sm.wildcards.engine
try:
    trace = run_case(sm.input.scene, engine, sm.params.rundir, overrides, **sm.params.options)
except (EngineError, SceneError) as err:
    message = f"{engine} run in {sm.params.rundir} failed: {err}"
    print(message)
    print(message, file=sys.__stderr__)
    raise SystemExit(1)
print(f"{engine}: {trace.meta['steps']} steps of {trace.meta['dt']:.3e} s in {trace.meta['wall_seconds']:.1f} s")
