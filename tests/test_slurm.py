"""The pipeline on a real Slurm cluster (project issue 7).

`ci/slurm/up.sh` brings up a single-node Slurm 22.05 cluster on this machine (Debian's
slurm-wlm and munge, slurmctld + slurmd on localhost, partition `debug`); these tests then
submit real jobs to it:

- a batch job running LIGGGHTS under `mpirun -np 2` inside its 2-task allocation;
- `damper run -e liggghts` inside a Slurm job step (`srun`), as the slurm executor and
  interactive users start it;
- the tiny pipeline (.test/config, one study) through `profiles/slurm` (`--executor slurm`),
  its LIGGGHTS cases on 2 MPI tasks, compared with the same configuration run locally; each
  job asked for the time and memory damper_analysis.resources estimates from its scene, the
  reference runs bundled into one group job;
- a job killed for memory (first attempt forced low) coming back with twice as much.

Needs root and Debian 12 (apt and daemons), so it runs only when CI_SLURM is set (.ci/run
sets it); a cluster that cannot start is skipped, saying why, on a workstation and a
failure in CI (CI set). The cluster is torn down afterwards
unless it was already up. About 3 minutes on 2 cores.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import in_ci

ROOT = Path(__file__).resolve().parents[1]
UP, DOWN = ROOT / "ci" / "slurm" / "up.sh", ROOT / "ci" / "slurm" / "down.sh"
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
DAMPER = str(Path(sys.executable).with_name("damper"))

pytestmark = pytest.mark.slurm

# The same input, binaries and MPI decomposition give the same floating-point operations in
# the same order, so a cluster run must reproduce the local one to the last digit; 1e-12
# only absorbs the 17-digit text round trip. A real difference (another time step, another
# number of ranks, another scene) shows at 1e-6 or far above.
RTOL, ATOL = 1e-12, 1e-300
# Sidecar/metric keys that measure the machine, not the physics.
TIMING_KEYS = re.compile(r"wall|seconds|us_per_step|cpu|host|date|time_s$")


def _env() -> dict:
    env = dict(os.environ)
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    return env


def _run(cmd, *, timeout, cwd=None, check=True) -> subprocess.CompletedProcess:
    proc = subprocess.run([str(c) for c in cmd], cwd=cwd, env=_env(), capture_output=True, text=True, timeout=timeout)
    if check and proc.returncode != 0:
        tail = "\n".join((proc.stdout + proc.stderr).splitlines()[-40:])
        pytest.fail(f"{' '.join(map(str, cmd[:4]))} ... failed (exit {proc.returncode}):\n{tail}")
    return proc


def _cluster_answers() -> bool:
    if shutil.which("scontrol") is None:
        return False
    return subprocess.run(["scontrol", "ping"], capture_output=True, timeout=30).returncode == 0


@pytest.fixture(scope="module")
def cluster():
    """A running single-node cluster for this module; torn down if this fixture started it."""
    if not os.environ.get("CI_SLURM"):
        pytest.skip(
            "CI_SLURM is not set: these tests install and start Slurm (root, Debian 12); set CI_SLURM=1 to run them"
        )
    # On a workstation a cluster that cannot start is a skip, saying why; in CI it is a
    # failure: a green CI whose cluster never came up has not tested the cluster.
    give_up = pytest.fail if in_ci() else pytest.skip
    was_up = _cluster_answers()
    try:
        proc = subprocess.run(["bash", str(UP)], capture_output=True, text=True, timeout=600)
    except (OSError, subprocess.TimeoutExpired) as err:
        give_up(f"the Slurm cluster could not start: {err}")
    if proc.returncode != 0:
        tail = "\n".join((proc.stdout + proc.stderr).strip().splitlines()[-5:])
        give_up(f"the Slurm cluster could not start (ci/slurm/up.sh exit {proc.returncode}): {tail}")
    yield
    if not was_up:
        subprocess.run(["bash", str(DOWN)], capture_output=True, timeout=120)


# --- the cluster itself ------------------------------------------------------------------------

DECK = """units si
atom_style granular
boundary f f f
processors 2 1 1
region box block 0 0.2 0 0.01 0 0.01 units box
create_box 1 box
"""


def test_batch_job_runs_liggghts_on_two_mpi_ranks(cluster, tmp_path):
    """sbatch a 2-task job whose script starts `mpirun -np 2 liggghts`: both ranks start,
    inside the allocation Slurm made (2 tasks on the node)."""
    (tmp_path / "in.grid").write_text(DECK)
    script = tmp_path / "job.sh"
    script.write_text(
        "#!/bin/bash\n"
        'echo "tasks=$SLURM_NTASKS nodes=$SLURM_JOB_NUM_NODES"\n'
        "mpirun --allow-run-as-root -np 2 liggghts -in in.grid -log none\n"
    )
    _run(
        ["sbatch", "--wait", "--ntasks=2", "--mem=500", "--time=5", "--output=job.out", script.name],
        cwd=tmp_path,
        timeout=180,
    )
    out = (tmp_path / "job.out").read_text()
    assert "tasks=2 nodes=1" in out
    assert "2 by 1 by 1 MPI processor grid" in out, out


def test_liggghts_runs_inside_a_job_step(cluster, tmp_path):
    """`srun damper run -e liggghts`: a job step sets SLURM_STEP_ID, from which OpenMPI
    concludes that `liggghts` was launched by srun as an MPI rank (and Debian's OpenMPI has
    no Slurm PMI to join it); the adapter must start LIGGGHTS as on a workstation. The run
    must finish with a trace whose 20 ms of free fall (the sphere lands at 0.1 s) keeps its
    kinetic + potential energy: velocity Verlet is exact under a constant force, measured
    7e-14 of E0 (a local run of the same command); asked 1e-10."""
    scene = ROOT / "config" / "scenes" / "single_drop.yaml"
    out = tmp_path / "drop"
    _run(
        [
            "srun",
            "-n1",
            "--mem=1000",
            "--time=5",
            DAMPER,
            "run",
            scene,
            "-e",
            "liggghts",
            "-o",
            out,
            "-q",
            "--set",
            "numerics.duration=0.02",
        ],
        timeout=300,
    )
    meta = json.loads((out / "trace.json").read_text())
    assert meta["engine"] == "liggghts" and meta["steps"] > 0
    t = pd.read_csv(out / "trace.csv")
    assert len(t) >= 100 and t["t"].iloc[-1] == pytest.approx(0.02, rel=1e-3)
    energy = (t["e_part_kin"] + t["e_part_pot"] + t["e_part_rot"]).to_numpy()
    assert np.max(np.abs(energy - energy[0])) < 1e-10 * energy[0]
    assert (t["e_contact"] == 0).all()  # still falling: no contact yet


# --- the pipeline through profiles/slurm versus locally ---------------------------------------


def _tiny_config(workdir: Path, *, liggghts_mpi: int, timestep_fraction: float | None = None) -> Path:
    """The CI tiny config (.test/config/config.yaml), cut to what a cluster check needs:
    the `number` study (2 cases), seed 1, reference + LIGGGHTS (on `liggghts_mpi` ranks),
    no calibration, verification or accuracy stage (they add runs, not cluster features).
    `timestep_fraction` replaces the config's step (a finer one makes a run last longer)."""
    config = yaml.safe_load((ROOT / ".test" / "config" / "config.yaml").read_text())
    studies = yaml.safe_load((ROOT / ".test" / "config" / "studies" / "tiny.yaml").read_text())
    studies["base"] = str(ROOT / "config" / "scenes" / "baseline.yaml")
    studies["studies"] = {"number": studies["studies"]["number"]}
    (workdir / "config").mkdir(parents=True)
    study_file = workdir / "config" / "tiny_number.yaml"
    study_file.write_text(yaml.safe_dump(studies, sort_keys=False))
    config.update(
        studies=[str(study_file)],
        engines=["reference", "liggghts"],
        seeds=[1],
        skip_unavailable_engines=False,
        engine_options={"liggghts": {"mpi": liggghts_mpi}},
    )
    config["calibration"]["enabled"] = False
    config["verification"]["enabled"] = False
    config.pop("accuracy", None)  # absent = disabled
    if timestep_fraction is not None:
        config["overrides"]["numerics.timestep_fraction"] = timestep_fraction
    path = workdir / "config" / "config.yaml"
    path.write_text(yaml.safe_dump(config, sort_keys=False))
    return path


# Pending reasons that no amount of waiting resolves: the job asks for more than the
# partition or the node has (CPUs, memory, time).
HOPELESS = ("PartitionConfig", "PartitionTimeLimit", "PartitionNodeLimit", "BadConstraints", "ReqNodeNotAvail")


def _snakemake(workdir: Path, *profile_args: str, timeout: float) -> None:
    """Run the pipeline in workdir; fail early, naming the jobs, if slurm can never start one
    of them (the executor would wait for it until the timeout)."""
    cmd = [SNAKEMAKE, "--snakefile", ROOT / "Snakefile", "--directory", workdir, *profile_args]
    log = workdir / "snakemake.out"
    deadline = time.monotonic() + timeout
    with open(log, "w") as out:
        proc = subprocess.Popen([str(c) for c in cmd], cwd=ROOT, env=_env(), stdout=out, stderr=subprocess.STDOUT)
        try:
            while True:
                try:
                    proc.wait(timeout=5)
                    break
                except subprocess.TimeoutExpired:
                    pass
                stuck = _hopeless_jobs(workdir)
                if stuck or time.monotonic() > deadline:
                    # SIGINT: Snakemake cancels its slurm jobs (SIGTERM would wait for them)
                    proc.send_signal(signal.SIGINT)
                    try:
                        proc.wait(timeout=30)
                    except subprocess.TimeoutExpired:
                        pass
                    if stuck:
                        subprocess.run(["scancel", *[j.split()[0] for j in stuck]], capture_output=True)
                        pytest.fail(
                            f"slurm can never start these jobs (they ask for more than the cluster has): {stuck}"
                        )
                    pytest.fail(f"the pipeline took longer than {timeout} s; its output: {log}")
        finally:
            if proc.poll() is None:
                proc.kill()
    if proc.returncode != 0:
        tail = "\n".join(log.read_text().splitlines()[-60:])
        pytest.fail(f"snakemake in {workdir} failed (exit {proc.returncode}):\n{tail}")


def _hopeless_jobs(workdir: Path) -> list[str]:
    """Pending jobs submitted from workdir whose reason is in HOPELESS, as 'id (reason)'."""
    out = subprocess.run(["squeue", "-h", "-t", "PD", "-o", "%i|%r|%Z"], capture_output=True, text=True).stdout
    rows = [line.split("|") for line in out.splitlines() if line.count("|") == 2]
    return [f"{i} ({r})" for i, r, wd in rows if r in HOPELESS and Path(wd) == workdir]


def _numbers(obj, prefix=""):
    """Every number in a JSON document, by dotted path, timing entries left out."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            if not TIMING_KEYS.search(str(k)):
                yield from _numbers(v, f"{prefix}{k}.")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _numbers(v, f"{prefix}{i}.")
    elif isinstance(obj, (int, float)) and not isinstance(obj, bool):
        yield prefix.rstrip("."), float(obj)


def _slurm_jobs(workdir: Path) -> dict[str, dict]:
    """{comment: {tasks, cpus, mem_mb, minutes}} of the slurm jobs this run submitted, from
    the executor's per-job logs (kept on request) and slurmctld, which remembers finished
    jobs for MinJobAge = 300 s (ci/slurm/slurm.conf.in); the comment names the rule (or
    group) and wildcards. A retried job appears once, as its last attempt."""
    return dict(_slurm_job_list(workdir))


def _slurm_job_list(workdir: Path) -> list[tuple[str, dict]]:
    """(comment, request) of every slurm job this run submitted, retries included, in
    the order of submission."""
    jobs = []
    for log in sorted((workdir / ".snakemake" / "slurm_logs").rglob("*.log"), key=lambda p: int(p.stem)):
        info = subprocess.run(["scontrol", "show", "job", log.stem], capture_output=True, text=True).stdout
        m = re.search(r"Comment=(\S+)", info)
        if m:
            jobs.append((m.group(1), {**_job_request(info), "log": log}))
    return jobs


def _job_request(info: str) -> dict:
    """What a job asked slurm for, from `scontrol show job`."""
    field = lambda name: re.search(rf"\b{name}=(\S+)", info).group(1)
    mem = re.fullmatch(r"(\d+)([MG])", field("MinMemoryNode"))
    h, m, s = (int(x) for x in field("TimeLimit").split(":")[-3:])
    return {
        "tasks": int(field("NumTasks")),
        "cpus": int(field("NumCPUs")),
        "mem_mb": int(mem.group(1)) * (1024 if mem.group(2) == "G" else 1),
        "minutes": 60 * h + m + s / 60,
        "state": field("JobState"),
    }


def _expected_requests(workdir: Path, runs: list[Path], mpi: int) -> dict[str, dict]:
    """What damper_analysis.resources asks for each run (first attempt), by engine/case."""
    from damper_analysis.model.scene import load_scene
    from damper_analysis.studies import resources

    out = {}
    for run in runs:
        study, case, engine, seed = run.parts[-4:]
        scene = load_scene(workdir / "results" / "scenes" / study / case / f"{seed}.yaml")
        ranks = mpi if engine == "liggghts" else 1
        out[f"{engine}/{case}"] = {
            "mem_mb": resources.run_mem_mb(scene, engine, ranks=ranks),
            "minutes": resources.run_minutes(scene, engine, ranks=ranks),
        }
    return out


def test_tiny_pipeline_on_slurm_equals_the_local_run(cluster, tmp_path):
    mpi = 2
    on_slurm, local = tmp_path / "slurm", tmp_path / "local"
    _tiny_config(on_slurm, liggghts_mpi=mpi)
    _tiny_config(local, liggghts_mpi=mpi)

    # The cluster run: profiles/slurm as a user would run it, plus what this CI cluster
    # needs: no accounting database, so job states come from squeue (the plugin's default
    # is sacct); a short first poll. `--workflow-profile none`: profiles/default is the
    # local profile and would otherwise be layered over profiles/slurm.
    _snakemake(
        on_slurm,
        "--profile",
        str(ROOT / "profiles" / "slurm"),
        "--workflow-profile",
        "none",
        "--slurm-status-command",
        "squeue",
        "--slurm-init-seconds-before-status-checks",
        "5",
        "--slurm-keep-successful-logs",
        timeout=420,
    )

    # Every LIGGGHTS case was a 2-task Slurm job, and LIGGGHTS ran on 2 ranks in it.
    ligs = sorted(on_slurm.glob("results/runs/*/*/liggghts/seed*"))
    assert ligs, "no LIGGGHTS run in the cluster results"
    for run in ligs:
        assert "2 by 1 by 1 MPI processor grid" in (run / "liggghts.log").read_text(), run
        assert json.loads((run / "trace.json").read_text())["mpi"] == mpi
    jobs = _slurm_jobs(on_slurm)
    lig_jobs = {c: j for c, j in jobs.items() if c.startswith("rule_run_case") and "liggghts" in c}
    assert len(lig_jobs) == len(ligs) and all(j["tasks"] == mpi for j in lig_jobs.values()), jobs

    # Each job asked for the time and memory estimated from its scene: a LIGGGHTS run as
    # damper_analysis.resources computes it for 2 ranks; the reference runs, bundled in one
    # group job, for the sum of their memory and CPUs and the longest of their times.
    want = _expected_requests(on_slurm, sorted(on_slurm.glob("results/runs/*/*/*/seed*")), mpi)
    for comment, job in lig_jobs.items():
        case = re.search(r"wildcards_number_(\w+?)_liggghts", comment).group(1)
        assert (job["mem_mb"], job["minutes"]) == (
            want[f"liggghts/{case}"]["mem_mb"],
            want[f"liggghts/{case}"]["minutes"],
        ), (comment, job, want)
    refs = [k for k in want if k.startswith("reference/")]
    groups = {c: j for c, j in jobs.items() if "reference_runs" in c}
    assert len(groups) == 1, f"the {len(refs)} reference runs should be one slurm job: {jobs}"
    (group,) = groups.values()
    assert group["mem_mb"] == sum(want[k]["mem_mb"] for k in refs), (group, want)
    assert group["minutes"] == max(want[k]["minutes"] for k in refs), (group, want)
    assert (group["cpus"], group["tasks"]) == (len(refs), 1), group

    # The same configuration locally (profiles/default, 2 cores).
    _snakemake(local, "--profile", str(ROOT / "profiles" / "default"), "--cores", "2", timeout=300)

    runs = sorted(p.relative_to(local) for p in local.glob("results/runs/*/*/*/seed*"))
    assert len(runs) == 4  # 2 cases x 2 engines x 1 seed
    for run in runs:
        a = pd.read_csv(on_slurm / run / "trace.csv")
        b = pd.read_csv(local / run / "trace.csv")
        assert list(a.columns) == list(b.columns) and len(a) == len(b), run
        np.testing.assert_allclose(a.to_numpy(), b.to_numpy(), rtol=RTOL, atol=ATOL, err_msg=str(run))
        ma = dict(_numbers(json.loads((on_slurm / run / "metrics.json").read_text())))
        mb = dict(_numbers(json.loads((local / run / "metrics.json").read_text())))
        assert ma.keys() == mb.keys(), run
        for key in ma:
            assert math.isclose(ma[key], mb[key], rel_tol=RTOL, abs_tol=ATOL) or (
                math.isnan(ma[key]) and math.isnan(mb[key])
            ), f"{run}: {key} {ma[key]} != {mb[key]}"
    # and the study's table of runs (decay times, dissipation by mechanism) is the same
    key = ["study", "case", "engine", "seed"]
    sa = pd.read_csv(on_slurm / "results" / "summary" / "runs.csv").sort_values(key, ignore_index=True)
    sb = pd.read_csv(local / "results" / "summary" / "runs.csv").sort_values(key, ignore_index=True)
    assert sa[key].equals(sb[key])
    physics = [c for c in sa.select_dtypes("number").columns if not TIMING_KEYS.search(c)]
    np.testing.assert_allclose(sa[physics].to_numpy(float), sb[physics].to_numpy(float), rtol=RTOL, atol=ATOL)


def test_a_job_killed_for_memory_comes_back_with_twice_as_much(cluster, tmp_path):
    """profiles/slurm retries a failed job with `attempt` + 1, and run_case's resources
    double with it. The first attempt of one reference run is forced to 300 MB, below the
    ~450 MB such a job holds (two Snakemake processes and the solver; sstat, ci/slurm/README.md):
    slurm kills it for memory, and it comes back with 600 MB and twice the estimated time
    (the time is still damper_analysis.resources' estimate: set-resources replaced only the
    memory). Slurm sees the memory by polling every 2 s (no cgroups, ci/slurm/slurm.conf.in),
    so the run is made to last ~10 s (a step of 0.02 of the critical one, not 0.25): a job
    that ends between two polls would never be caught."""
    from damper_analysis.model.scene import load_scene
    from damper_analysis.studies import resources

    workdir = tmp_path / "retry"
    _tiny_config(workdir, liggghts_mpi=1, timestep_fraction=0.02)
    target = "results/runs/number/n6/reference/seed1/metrics.json"
    _snakemake(
        workdir,
        target,
        "--profile",
        str(ROOT / "profiles" / "slurm"),
        "--workflow-profile",
        "none",
        "--slurm-status-command",
        "squeue",
        "--slurm-init-seconds-before-status-checks",
        "5",
        "--slurm-keep-successful-logs",
        "--set-resources",
        "run_case:mem_mb=300*2**(attempt-1)",
        timeout=240,
    )
    assert (workdir / target).exists()
    attempts = [job for _, job in _slurm_job_list(workdir)]
    assert len(attempts) >= 2, attempts  # retries: 2 allows up to three
    minutes = resources.run_minutes(load_scene(workdir / "results/scenes/number/n6/seed1.yaml"), "reference")
    for i, job in enumerate(attempts):
        assert (job["mem_mb"], job["minutes"]) == (300 * 2**i, minutes * 2**i), attempts
    for job in attempts[:-1]:
        assert "exceeded memory limit" in job["log"].read_text(), job
    assert attempts[-1]["state"] == "COMPLETED", attempts
