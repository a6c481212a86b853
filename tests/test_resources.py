"""Cluster resources of a run from its scene (damper_analysis.resources): time grows with the
steps and the particles, memory with the particles and the MPI ranks, both double on every
retry and never fall below their floors; bad input is refused, naming it."""

from __future__ import annotations

import pytest

from damper_analysis.model.packaged import config_path
from damper_analysis.model.scene import load_scene
from damper_analysis.studies import resources as r

BASELINE = config_path("scenes", "baseline.yaml")


def scene(**over):
    """The baseline scene with dotted overrides given as keyword arguments (a__b = a.b)."""
    return load_scene(BASELINE, {k.replace("__", "."): v for k, v in over.items()})


def test_steps_are_the_steps_an_engine_takes(tmp_path):
    # a short run of the reference solver: the estimate counts what it really steps
    # (settling + run after release), not a formula of its own
    from damper_analysis.runner import run_scene

    s = scene(particles__count=4, numerics__duration=0.004, numerics__settling_time=0.002)
    trace, _ = run_scene(s, "reference", tmp_path)
    assert r.run_steps(s) == trace.meta["steps"] + trace.meta["solver_info"]["settle_steps"]


def test_compute_time_is_proportional_to_the_steps():
    # a run twice as long at the same step and particles: twice the time loop
    short, long = scene(numerics__duration=1.0), scene(numerics__duration=2.0)
    ratio = r.compute_seconds(long, "reference") / r.compute_seconds(short, "reference")
    assert ratio == pytest.approx(r.run_steps(long) / r.run_steps(short), rel=1e-12)
    assert ratio > 1.8  # settling (0.15 s) is common to both


def test_cost_per_step_matches_the_benches_it_comes_from():
    # bench/bench_engines.py at 70 spheres; bench/bench_mpi.py at 20,000 spheres on 1 rank;
    # bench/bench_reference.py on its dense bed (CPU time, 2026-12-19): the reference 15.8
    # us/step at 70 spheres, 0.30-0.32 us per particle-step at 7,000 on a machine at load
    # 6-9 and 0.62 at load 8 with the caches shared.  The model is a line rounded up from
    # them: within 35 % at 70 spheres (YADE's bench spread is 32-48 us), within 1 % at the
    # LIGGGHTS points it was drawn through; the reference's at most 2.1 x its dense-bed
    # cost at 70 and between its quiet and loaded costs at 7,000.
    assert r.step_us("liggghts", 70) == pytest.approx(12.8, rel=0.05)
    assert r.step_us("liggghts", 20_000) == pytest.approx(1460, rel=0.01)
    assert 15.8 <= r.step_us("reference", 70) <= 15.8 * 2.1
    assert 0.32 * 7000 <= r.step_us("reference", 7000) <= 0.62 * 7000
    assert 32 <= r.step_us("yade", 70) <= 48


def test_mpi_speed_up_at_large_size_and_exchange_cost_at_small():
    # 20,000 spheres on 2 ranks: bench_mpi's speed-up 1.49 within 10 %
    speed_up = r.step_us("liggghts", 20_000) / r.step_us("liggghts", 20_000, ranks=2)
    assert speed_up == pytest.approx(1460 / 980, rel=0.10)
    # 6 spheres: 2 ranks are slower than 1 (measured 26 against 11 us/step)
    assert r.step_us("liggghts", 6, ranks=2) > r.step_us("liggghts", 6)


def test_runtime_grows_with_the_particles():
    small, large = scene(particles__count=20), scene(particles__count=120)
    for engine in r.COSTS:
        assert r.compute_seconds(large, engine) > r.compute_seconds(small, engine)


def test_runtime_of_a_long_run_by_hand():
    # The baseline run for 20 s: dt = 0.1 of the critical step 2.995e-6 s (`damper check`),
    # so (0.15 + 20) s / 2.9954e-7 s = 6.727e7 steps. By hand from the cost lines:
    # YADE 7 + 0.50 x 70 = 42 us/step: (30 + 20 + 2825 s) x 3 / 60 = 143.8 -> 144 min;
    # LIGGGHTS on 2 ranks (8 + 0.073 x 70) / (0.75 x 2) + 20 = 28.7 us/step -> 99.2 -> 100 min;
    # a calibration of 16 reference runs, 2 + 0.33 x 70 = 25.1 us/step:
    # (30 + 30 + 16 x 1688.5 s) x 3 / 60 = 1353.8 -> 1354 min.
    s = scene(numerics__duration=20.0)
    assert r.run_steps(s) == pytest.approx(20.15 / 2.9954e-7, rel=1e-4)
    assert r.run_minutes(s, "yade") == 144
    assert r.run_minutes(s, "liggghts", ranks=2) == 100
    assert r.run_minutes(s, "reference", runs=16) == 1354
    # memory, with 20 s / 1 ms + 2 = 20,002 trace rows of 2 kB: YADE (700 + 16 kB x 70
    # + 39.1) x 1.5 = 1110.3 -> 1111 MB; LIGGGHTS on 2 ranks (750 + 2 kB x 70 + 39.1 + 40)
    # x 1.5 = 1243.8 -> 1244 MB
    assert r.run_mem_mb(s, "yade") == 1111
    assert r.run_mem_mb(s, "liggghts", ranks=2) == 1244


def test_memory_grows_with_particles_and_ranks():
    few, many = scene(particles__count=20), scene(particles__count=20_000, particles__diameter=0.0005)
    for engine in r.COSTS:
        assert r.run_mem_mb(many, engine) > r.run_mem_mb(few, engine)
    # YADE keeps ~14 kB per sphere (measured): 20,000 more spheres cost > 200 MB
    assert r.run_mem_mb(many, "yade") - r.run_mem_mb(few, "yade") > 200
    assert r.run_mem_mb(few, "liggghts", ranks=4) > r.run_mem_mb(few, "liggghts", ranks=1)


def test_memory_covers_the_measured_job_footprint():
    # whole-job MaxRSS on the CI cluster with 6 spheres (sstat): an estimate below it
    # would be killed on every first attempt
    s = scene(particles__count=6)
    measured = {"reference": 444, "yade": 687}
    for engine, mb in measured.items():
        assert r.run_mem_mb(s, engine) >= 1.2 * mb
    # LIGGGHTS on 2 ranks: killed at 919-937 MB summed RSS (Slurm's accounting) on 2026-12-25
    assert r.run_mem_mb(s, "liggghts", ranks=2) >= 1.2 * 937


@pytest.mark.parametrize("engine", sorted(r.COSTS))
def test_every_retry_doubles_time_and_memory(engine):
    s = scene()
    t1, m1 = r.run_minutes(s, engine), r.run_mem_mb(s, engine)
    for attempt in (2, 3, 4):
        assert r.run_minutes(s, engine, attempt) == t1 * 2 ** (attempt - 1)
        assert r.run_mem_mb(s, engine, attempt) == m1 * 2 ** (attempt - 1)


def test_floors_hold_for_a_tiny_run_and_retries_still_grow():
    s = scene(
        particles__count=1, numerics__duration=0.01, numerics__output_interval=0.001, numerics__settling_time=0.01
    )
    assert r.run_minutes(s, "reference") == r.MIN_MINUTES
    assert r.run_mem_mb(s, "reference") >= r.MIN_MEM_MB
    assert r.run_minutes(s, "reference", 2) == 2 * r.MIN_MINUTES


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda s: r.run_minutes(s, "lammps"), "engine 'lammps' has no cost model; allowed: reference, liggghts, yade"),
        (lambda s: r.run_mem_mb(s, "reference", 0), "attempt 0 must be an integer >= 1"),
        (lambda s: r.run_minutes(s, "liggghts", ranks=0), "ranks 0 must be an integer >= 1"),
        (lambda s: r.run_minutes(s, "reference", runs=0), "runs 0 must be an integer >= 1"),
    ],
)
def test_bad_input_is_refused_naming_it(call, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        call(scene())
