"""Cluster resources of one engine run (Slurm's --time and --mem), estimated from its scene.

Wall time = Snakemake's start-up in the job + the engine's start-up + steps x cost per
step, with steps = (settling_time + duration) / dt (dt as the run resolves it,
`timestep.stable_derived`) and a cost per step linear in the particle count. Memory = the
job's footprint with a handful of particles (Snakemake inside the job, the script, the
engine) + a share per particle (+ one engine process per extra MPI rank). Both are
multiplied by a safety factor, never below a floor, and doubled on every retry (Snakemake's
`attempt` 2, 3, ...): a job Slurm kills for time or memory comes back with twice as much.

Where the numbers come from (this 2-core machine; README "Measured here"):
- cost per step, on a quiet machine: bench/bench_engines.py (baseline, 70 steel 4 mm
  spheres): LIGGGHTS 12.8, YADE -j1 32-48 us/step, the reference 5.3 (docs/results/cost/);
  bench/bench_reference.py on a dense settled bed (2.5 contacts a sphere; 2026-12-19,
  CPU time, load 6-9): the reference 15.8 us/step at 70 spheres, 0.28 us per
  particle-step at 700, 0.30-0.32 at 7,000 (0.62 at load 8, where the other jobs share the
  caches); the reference's line is drawn above the dense bed's 7,000-sphere cost, so it
  covers the 70-sphere beds too;
  bench/bench_mpi.py: LIGGGHTS on a 20,000-sphere long box 1,460 us/step on 1 rank, 980 on
  2 (speed-up 1.5 = 0.75 x ranks). LIGGGHTS' line is the one through its two measured
  points (70 and 20,000 spheres); the reference's and YADE's are rounded up from theirs.
- TIME_SAFETY: in the pipeline (two jobs on the 2 shared cores, results/runs/*/trace.json)
  the engines ran 1.2-1.7 x slower per step than in the benches at 30-160 spheres, up to
  2.5 x (YADE, 20,000 spheres, load 4) and 3 x on a few short runs.
- MPI exchange: LIGGGHTS on 6 spheres ran 26 us/step on 2 ranks against 11 on 1: below a
  few hundred spheres per rank the halo exchange, not the contacts, sets the pace.
- memory: `sstat` MaxRSS of whole jobs on the CI cluster (ci/slurm, the tiny pipeline, 6
  spheres): reference 444, LIGGGHTS on 2 ranks 535, YADE 687 MB, of which ~260 MB are the
  two Snakemake processes of the job; per particle, from the peak RSS of `damper run` at
  70, 2,000 and 20,000 spheres: reference and LIGGGHTS 1.6 kB, YADE 14 kB; an extra
  LIGGGHTS rank 15-40 MB; per output row, ROW_KB (the trace table, its CSV text and the
  engine's own row file while it is parsed, rounded up: 20 columns of 17-digit numbers).
- the neighbour grid, which grows with the box and shrinks with the spheres (a 5 m box of
  4 mm spheres: 10^9 cells): the reference's linked cells over the box (16 bytes a cell,
  its cell_head and cell_fill, written whole at every rebuild), LIGGGHTS' bins of half its
  neighbour cutoff over the whole simulation domain, the box's excursion included
  (LIGGGHTS_BIN_BYTES of resident memory a bin, bench/bench_memory.py); YADE's
  InsertionSortCollider sorts bounds and has no grid.
- the reference's arrays at its start (`reference_allocation_mb`, counted from
  reference_solver/solver.py: its pair list has room for up to 256 partners a sphere when
  the sizes differ), which numpy takes in one piece whether or not they are touched:
  validation refuses a scene whose allocation exceeds the machine's memory.
A cluster whose nodes are slower, or a scene far from these, is covered by the safety
factors first and by the retries after; `set-resources` in profiles/slurm replaces an
estimate outright (ci/slurm/README.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from damper_analysis.model.derived import stable_derived
from damper_analysis.model.scene import Scene


@dataclass(frozen=True)
class EngineCost:
    """What one engine run costs, in the units of its measurement."""

    fixed_us: float  # per step with no particles: box, walls, output
    particle_us: float  # per particle-step
    startup_s: float  # interpreter, imports, JIT compile or engine start, deck, parsing
    base_mb: float  # resident memory of the whole job with a handful of particles
    particle_kb: float  # per particle (arrays, neighbour lists, contacts)
    rank_mb: float = 0.0  # each MPI rank beyond the first (another engine process)


COSTS = {
    # start-up: numba's compile when its cache is cold (~20 s); LIGGGHTS and YADE start in a few s
    "reference": EngineCost(fixed_us=2.0, particle_us=0.33, startup_s=30.0, base_mb=450.0, particle_kb=2.0),
    # LIGGGHTS' base: the whole job on 2 ranks with 6-12 spheres was killed by Slurm's
    # accounting at 919-937 MB (the sum of its processes' RSS: snakemake, the run script,
    # mpirun in its private network namespace, the ranks), where 535 MB was measured before
    "liggghts": EngineCost(
        fixed_us=8.0, particle_us=0.073, startup_s=20.0, base_mb=750.0, particle_kb=2.0, rank_mb=40.0
    ),
    "yade": EngineCost(fixed_us=7.0, particle_us=0.50, startup_s=20.0, base_mb=700.0, particle_kb=16.0),
}
MPI_EFFICIENCY = 0.75  # speed-up on N ranks = 0.75 N (bench/bench_mpi.py)
MPI_EXCHANGE_US = 20.0  # per step on more than one rank
JOB_STARTUP_S = 30.0  # Snakemake starting inside the job (two processes), before the script
TIME_SAFETY = 3.0  # a shared node runs 1.2-3 x slower than the benches (above)
MEM_SAFETY = 1.5  # RSS is polled (JobAcctGatherFrequency) and peaks between polls
MIN_MINUTES = 5  # schedulers round small limits badly; a short job still backfills
MIN_MEM_MB = 500
ROW_KB = 2.0
# Resident memory of one LIGGGHTS neighbour bin (bins of half the cutoff d_max + skin over
# the domain): 9.3-9.9 bytes, from the peak RSS of one sphere in boxes of 0.3 and 0.4 m
# less a 0.05 m box's (bench/bench_memory.py; LIGGGHTS' own count: 4.5 bytes a bin, its
# binhead and the mesh's bins beside it).
LIGGGHTS_BIN_BYTES = 10.0
REFERENCE_CELL_BYTES = 16  # cell_head and cell_fill, int64 each (reference_solver/solver.py)


def _cost(engine: str) -> EngineCost:
    if engine not in COSTS:
        raise ValueError(f"engine {engine!r} has no cost model; allowed: {', '.join(COSTS)}")
    return COSTS[engine]


def _check(attempt: int, ranks: int) -> None:
    if not isinstance(attempt, int) or attempt < 1:
        raise ValueError(f"attempt {attempt!r} must be an integer >= 1 (Snakemake's first try is 1)")
    if not isinstance(ranks, int) or ranks < 1:
        raise ValueError(f"ranks {ranks!r} must be an integer >= 1 (MPI processes of one run)")


def retry_factor(attempt: int) -> int:
    """x 2 per retry: 1, 2, 4, ... on attempts 1, 2, 3, ..."""
    _check(attempt, 1)
    return 2 ** (attempt - 1)


def run_steps(scene: Scene) -> int:
    """Time steps of a run: settling plus the run after release, at the resolved step."""
    d = stable_derived(scene)
    return d.settle_steps + d.steps


def step_us(engine: str, n_particles: int, ranks: int = 1) -> float:
    """Estimated cost of one step, microseconds."""
    _check(1, ranks)
    c = _cost(engine)
    us = c.fixed_us + c.particle_us * n_particles
    if ranks > 1:
        us = us / (MPI_EFFICIENCY * ranks) + MPI_EXCHANGE_US
    return us


def compute_seconds(scene: Scene, engine: str, ranks: int = 1) -> float:
    """Estimated time of the engine's time loop alone (no start-up, no safety factor)."""
    return run_steps(scene) * step_us(engine, scene.particles.count, ranks) * 1e-6


def run_minutes(scene: Scene, engine: str, attempt: int = 1, *, ranks: int = 1, runs: int = 1) -> int:
    """Slurm --time of a job that runs the scene `runs` times in one process (a calibration
    does), minutes: (start-up + runs x time loop) x safety, at least MIN_MINUTES, x 2 per retry."""
    _check(attempt, ranks)
    if not isinstance(runs, int) or runs < 1:
        raise ValueError(f"runs {runs!r} must be an integer >= 1")
    seconds = JOB_STARTUP_S + _cost(engine).startup_s + runs * compute_seconds(scene, engine, ranks)
    return max(MIN_MINUTES, math.ceil(TIME_SAFETY * seconds / 60)) * retry_factor(attempt)


def output_rows(scene: Scene) -> int:
    """Rows of the trace: one per output interval from the release, and the first."""
    return math.floor(scene.numerics.duration / scene.numerics.output_interval) + 2


def neighbour_cells(scene: Scene, engine: str) -> int:
    """Cells of the engine's neighbour grid: the reference's linked cells of at least
    2 r_max + skin over the box, LIGGGHTS' bins of half d_max + skin over its simulation
    domain; none for YADE (a sort, no grid)."""
    groups = scene.particles.groups
    d_max, d_min = max(g.max_diameter for g in groups), min(g.min_diameter for g in groups)
    if engine == "reference":
        from reference_solver.solver import SKIN_FRACTION

        cell = d_max * (1 + SKIN_FRACTION)
        return math.prod(max(1, math.floor(side / cell)) for side in scene.container.inner_size)
    if engine == "liggghts":
        from damper_analysis.engines.liggghts.types import domain

        skin = 0.2 * d_min  # engines/liggghts/deck.py
        half_cut = 0.5 * (d_max + skin)
        return math.prod(max(1, math.ceil((hi - lo) / half_cut)) for lo, hi in domain(scene, d_max + skin))
    return 0


def grid_mb(scene: Scene, engine: str) -> float:
    """Memory of the engine's neighbour grid, MB."""
    per_cell = {"reference": REFERENCE_CELL_BYTES, "liggghts": LIGGGHTS_BIN_BYTES}.get(engine, 0.0)
    return per_cell * neighbour_cells(scene, engine) / 2**20


def reference_allocation_mb(scene: Scene, threads: int = 1) -> float:
    """What the reference solver allocates at its start, MB, counted from
    reference_solver/solver.py (`simulate`'s arrays, 2026-12-25): per pair slot (n x its
    max partners a sphere) the Verlet list and the pair contacts' columns, per sphere its
    state and its six wall contacts' columns, per cell the grid. Tangential and rolling
    columns only when their law part is on; the tests compare it with tracemalloc."""
    from reference_solver.solver import _max_contacts_per_row

    groups = scene.particles.groups
    n = scene.particles.count
    radii = [g.max_diameter / 2 for g in groups] + [g.min_diameter / 2 for g in groups]
    cap = n * _max_contacts_per_row(np.array(radii))
    tangential = scene.effects.friction  # its history (shear, old_shear) and columns (cri, crj, fd, fs)
    rolling = scene.effects.rolling_resistance
    # Verlet list: pi pj const adj old_pi old_pj active (81 B); pair columns: i j en fnd (48 B)
    per_slot = 81 + 48 + (48 + 64 if tangential else 0) + (24 if rolling else 0) + (72 if threads > 1 else 0)
    # state and its copies (264 B), index arrays (64 B), wall contacts: 6 rows of 48 B (+ 64, + 24)
    per_sphere = 264 + 64 + 6 * (48 + (64 if tangential else 0) + (24 if rolling else 0)) + (144 if tangential else 0)
    cells = REFERENCE_CELL_BYTES * neighbour_cells(scene, "reference")
    return (cap * per_slot + n * per_sphere + cells) / 2**20


def run_mem_mb(scene: Scene, engine: str, attempt: int = 1, *, ranks: int = 1) -> int:
    """Slurm --mem of one run's job, MB: (base + per particle + per output row + the
    neighbour grid + per extra rank) x safety, at least MIN_MEM_MB, x 2 per retry."""
    _check(attempt, ranks)
    c = _cost(engine)
    mb = (
        c.base_mb
        + c.particle_kb * scene.particles.count / 1024
        + ROW_KB * output_rows(scene) / 1024
        + grid_mb(scene, engine)
        + c.rank_mb * (ranks - 1)
    )
    return max(MIN_MEM_MB, math.ceil(MEM_SAFETY * mb)) * retry_factor(attempt)
