"""The one run script of every study: each resolved scene of the rule's input on the
rule's engine, into the folder of the matching trace output (damper_analysis.runner:
render, run, parse, metrics). On failure the message, naming the engine's log, goes to
this rule's log and to the terminal, and no trace is written."""

import os

from damper_analysis.engines.process import prepare_job_environment
from damper_analysis.studies.job import logged, own_files

sm = snakemake
engine = sm.wildcards.engine
scenes = [sm.input.scene] if isinstance(sm.input.scene, str) else list(sm.input.scene)
traces = [sm.output.trace] if isinstance(sm.output.trace, str) else list(sm.output.trace)
with logged(sm, f"{engine} run in {', '.join(os.path.dirname(t) for t in traces)}"):
    # numba's threads and OpenMPI's Slurm support are read when an engine starts
    prepare_job_environment(sm.threads, int(sm.params.options.get("mpi") or 1))
    from damper_analysis.runner import run_case  # after: numba reads its thread count on import

    for scene, trace_file in zip(scenes, traces, strict=True):
        rundir = os.path.dirname(trace_file)
        trace = run_case(scene, engine, rundir, keep=own_files(sm, rundir), **sm.params.options)
        meta = trace.meta
        print(f"{engine}: {meta['steps']} steps of {meta['dt']:.3e} s in {meta['wall_seconds']:.1f} s")
