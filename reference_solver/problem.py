"""The input of one reference run: particles, walls, contact law, box dynamics, numerics.

Geometry (shared by every engine of the project): x is the vibration direction.  The box
is closed and rectangular with inner size (Lx, Ly, Lz); at box displacement X its inner
region is x in [X - Lx/2, X + Lx/2], y in [-Ly/2, Ly/2], z in [0, Lz].  Gravity, if on,
acts along -z.  The six walls are analytic planes that move with the box.

An effect is off when its parameter is None; a parameter that belongs to an effect or a
box motion that is off is an error, never silently ignored.
"""

from __future__ import annotations

import math
from dataclasses import KW_ONLY, dataclass, field

import numpy as np

BOX_MOTIONS = ("fixed", "free", "harmonic")


def _finite_positive(name, value, allow_zero=False):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={value!r}: must be a number") from None
    ok = math.isfinite(v) and (v >= 0.0 if allow_zero else v > 0.0)
    if not ok:
        rng = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name}={value!r}: must be a finite number {rng}")
    return v


def _must_be_none(name, value, why):
    if value is not None:
        raise ValueError(f"{name}={value!r}: not allowed {why} (must be None)")


@dataclass
class Problem:
    """One reference-solver run (SI units).

    Per-particle arrays (N,): radius, density, youngs, poisson; (N,3): pos, vel, omega.
    ``restitution_pp/pw`` are the law's coefficient (as LIGGGHTS ``coefficientRestitution``);
    see :mod:`reference_solver.restitution` for the restitution a collision achieves.
    The eleven fields up to ``restitution_pw`` may be given by position, the rest are
    keyword-only; ``box_size``, ``dt``, ``duration`` and ``output_interval`` are required.
    The run takes round(duration/dt) steps and writes a row every round(output_interval/dt)
    steps (plus the last step), at t = step * dt.
    """

    radius: np.ndarray
    density: np.ndarray
    youngs: np.ndarray
    poisson: np.ndarray
    pos: np.ndarray
    vel: np.ndarray
    omega: np.ndarray
    wall_youngs: float
    wall_poisson: float
    restitution_pp: float
    restitution_pw: float
    _: KW_ONLY  # everything below is keyword-only
    box_size: tuple  # (Lx, Ly, Lz), required
    dt: float  # required: no default time step
    duration: float
    output_interval: float
    friction_pp: float | None = None
    friction_pw: float | None = None
    rolling_pp: float | None = None
    rolling_pw: float | None = None
    # the tangential law with friction on: "mindlin" (the Hertz-Mindlin history spring),
    # "viscous_coulomb" (the paper's eq. 4, gamma_s in N s m^-3/2 per contact type) or
    # "coulomb" (eq. 2); see contact.py
    tangential: str = "mindlin"
    tangential_damping_pp: float | None = None
    tangential_damping_pw: float | None = None
    gravity: float | None = None
    box_motion: str = "fixed"
    box_mass: float | None = None
    box_stiffness: float | None = None
    box_damper: float | None = None
    box_x0: float = 0.0
    box_v0: float = 0.0
    harmonic_amplitude: float | None = None
    harmonic_frequency: float | None = None
    # a free box pushed by F(t) = drive_force sin(2 pi drive_frequency t), t from the release
    drive_force: float | None = None
    drive_frequency: float | None = None
    settle_time: float | None = None
    # the global damping of each particle's motion relative to the box (damping.py):
    # "off", "viscous" (F = -alpha m (v - v_box), coefficient alpha in 1/s) or "local"
    # (Cundall's F_k = -alpha_l |f_k| sign(v_k - v_box,k), coefficient alpha_l in (0, 1));
    # from the release (the settling stage runs without it)
    global_damping: str = "off"
    global_damping_coefficient: float | None = None
    record_particles: bool = False
    threads: int = 1  # kernel threads; results are the same bits for any count
    # derived, filled by __post_init__
    n_particles: int = field(init=False)

    # ------------------------------------------------------------------ validation
    def __post_init__(self):
        self._validate_particles()
        self._validate_materials_and_contacts()
        self._validate_box()
        self._validate_numerics()
        self._validate_initial_positions()

    def _array(self, name, shape_tail, n=None):
        value = getattr(self, name)
        try:
            a = np.array(value, dtype=np.float64)  # copy: the run must not alias the caller
        except (TypeError, ValueError):
            raise ValueError(f"{name}: must be a numeric array, got {type(value).__name__}") from None
        if n is None:
            if a.ndim != 1 or a.shape[0] < 1:
                raise ValueError(f"{name}: must be a 1-D array of length N >= 1, got shape {a.shape}")
        elif a.shape != (n, *shape_tail):
            raise ValueError(f"{name}: must have shape {(n, *shape_tail)}, got {a.shape}")
        if not np.all(np.isfinite(a)):
            bad = np.argwhere(~np.isfinite(a))[0]
            raise ValueError(f"{name}: non-finite value {a[tuple(bad)]!r} at index {tuple(int(b) for b in bad)}")
        setattr(self, name, np.ascontiguousarray(a))
        return a

    def _validate_particles(self):
        r = self._array("radius", ())
        n = r.shape[0]
        self.n_particles = n
        for name in ("density", "youngs", "poisson"):
            a = self._array(name, ())
            if a.shape[0] != n:
                raise ValueError(f"{name}: must have length N={n} (as radius), got {a.shape[0]}")
        for name in ("radius", "density", "youngs"):
            a = getattr(self, name)
            if np.any(a <= 0.0):
                i = int(np.argmax(a <= 0.0))
                raise ValueError(f"{name}[{i}]={a[i]!r}: must be > 0")
        nu = self.poisson
        if np.any((nu <= -1.0) | (nu >= 0.5)):
            i = int(np.argmax((nu <= -1.0) | (nu >= 0.5)))
            raise ValueError(f"poisson[{i}]={nu[i]!r}: must be in (-1, 0.5)")
        for name in ("pos", "vel", "omega"):
            self._array(name, (3,), n)

    def _validate_materials_and_contacts(self):
        self.wall_youngs = _finite_positive("wall_youngs", self.wall_youngs)
        nu = float(self.wall_poisson)
        if not (-1.0 < nu < 0.5):
            raise ValueError(f"wall_poisson={self.wall_poisson!r}: must be in (-1, 0.5)")
        self.wall_poisson = nu
        for name in ("restitution_pp", "restitution_pw"):
            v = getattr(self, name)
            try:
                e = float(v)
            except (TypeError, ValueError):
                raise ValueError(f"{name}={v!r}: must be a number in (0, 1]") from None
            if not (0.0 < e <= 1.0):
                raise ValueError(f"{name}={v!r}: must be in (0, 1] (the law's coefficientRestitution)")
            setattr(self, name, e)
        for a, b, what in (
            ("friction_pp", "friction_pw", "friction"),
            ("rolling_pp", "rolling_pw", "rolling resistance"),
        ):
            va, vb = getattr(self, a), getattr(self, b)
            if (va is None) != (vb is None):
                off, on = (a, b) if va is None else (b, a)
                raise ValueError(
                    f"{off}=None but {on}={getattr(self, on)!r}: {what} is on for both "
                    f"particle-particle and particle-wall contacts or off for both "
                    f"(give 0.0 to switch one kind of contact off)"
                )
            if va is not None:
                setattr(self, a, _finite_positive(a, va, allow_zero=True))
                setattr(self, b, _finite_positive(b, vb, allow_zero=True))
        laws = ("mindlin", "viscous_coulomb", "coulomb")
        if self.tangential not in laws:
            raise ValueError(f"tangential={self.tangential!r}: must be one of {laws}")
        if self.tangential != "mindlin" and self.friction_pp is None:
            raise ValueError(f"tangential={self.tangential!r}: a friction law needs friction_pp and friction_pw")
        for name in ("tangential_damping_pp", "tangential_damping_pw"):
            if self.tangential == "viscous_coulomb":
                setattr(self, name, _finite_positive(name, getattr(self, name)))
            else:
                _must_be_none(
                    name, getattr(self, name), f"with tangential={self.tangential!r} (only 'viscous_coulomb')"
                )
        if self.gravity is not None:
            self.gravity = _finite_positive("gravity", self.gravity)
        kinds = ("off", "viscous", "local")
        if self.global_damping not in kinds:
            raise ValueError(f"global_damping={self.global_damping!r}: must be one of {kinds}")
        name, c = "global_damping_coefficient", self.global_damping_coefficient
        if self.global_damping == "off":
            _must_be_none(name, c, "with global_damping='off'")
        else:
            c = self.global_damping_coefficient = _finite_positive(name, c)
            if self.global_damping == "local" and not c < 1.0:
                raise ValueError(f"{name}={c!r}: must be in (0, 1) with global_damping='local' (dimensionless)")

    def _validate_box(self):
        try:
            bs = tuple(float(v) for v in self.box_size)
        except (TypeError, ValueError):
            raise ValueError(f"box_size={self.box_size!r}: must be three lengths (Lx, Ly, Lz)") from None
        if len(bs) != 3 or not all(math.isfinite(v) and v > 0 for v in bs):
            raise ValueError(f"box_size={self.box_size!r}: must be three finite lengths > 0 (Lx, Ly, Lz)")
        self.box_size = bs
        dmax = 2.0 * float(np.max(self.radius))
        for L, axis in zip(bs, "xyz"):
            if L <= dmax:
                raise ValueError(f"box_size={bs!r}: L{axis}={L} must exceed the largest particle diameter {dmax}")
        m = self.box_motion
        if m not in BOX_MOTIONS:
            raise ValueError(f"box_motion={m!r}: must be one of {BOX_MOTIONS}")
        self.box_x0 = float(self.box_x0)
        self.box_v0 = float(self.box_v0)
        if not (math.isfinite(self.box_x0) and math.isfinite(self.box_v0)):
            raise ValueError(f"box_x0={self.box_x0!r}, box_v0={self.box_v0!r}: must be finite")
        if m == "free":
            self.box_mass = _finite_positive("box_mass", self.box_mass)
            self.box_stiffness = _finite_positive("box_stiffness", self.box_stiffness)
            if self.box_damper is not None:
                self.box_damper = _finite_positive("box_damper", self.box_damper, allow_zero=True)
            _must_be_none("harmonic_amplitude", self.harmonic_amplitude, "unless box_motion='harmonic'")
            _must_be_none("harmonic_frequency", self.harmonic_frequency, "unless box_motion='harmonic'")
            if (self.drive_force is None) != (self.drive_frequency is None):
                raise ValueError(
                    f"drive_force={self.drive_force!r}, drive_frequency={self.drive_frequency!r}: "
                    "give both (a driving force) or neither"
                )
            if self.drive_force is not None:
                self.drive_force = _finite_positive("drive_force", self.drive_force)
                self.drive_frequency = _finite_positive("drive_frequency", self.drive_frequency)
        else:
            why = f"with box_motion={m!r} (only for 'free')"
            _must_be_none("drive_force", self.drive_force, why)
            _must_be_none("drive_frequency", self.drive_frequency, why)
            _must_be_none("box_mass", self.box_mass, why)
            _must_be_none("box_stiffness", self.box_stiffness, why)
            _must_be_none("box_damper", self.box_damper, why)
            if self.box_v0 != 0.0:
                raise ValueError(f"box_v0={self.box_v0!r}: must be 0 with box_motion={m!r} (only 'free' starts moving)")
        if m == "harmonic":
            self.harmonic_amplitude = _finite_positive("harmonic_amplitude", self.harmonic_amplitude)
            self.harmonic_frequency = _finite_positive("harmonic_frequency", self.harmonic_frequency)
            if self.box_x0 != 0.0:
                raise ValueError(f"box_x0={self.box_x0!r}: must be 0 with box_motion='harmonic' (X = A sin(2 pi f t))")
        elif m == "fixed":
            _must_be_none("harmonic_amplitude", self.harmonic_amplitude, "unless box_motion='harmonic'")
            _must_be_none("harmonic_frequency", self.harmonic_frequency, "unless box_motion='harmonic'")
        if self.settle_time is not None:
            self.settle_time = _finite_positive("settle_time", self.settle_time)

    def _validate_numerics(self):
        self.dt = _finite_positive("dt", self.dt)
        self.duration = _finite_positive("duration", self.duration)
        self.output_interval = _finite_positive("output_interval", self.output_interval)
        if self.duration < self.dt:
            raise ValueError(f"duration={self.duration!r}: must be >= dt={self.dt!r}")
        if not (self.dt <= self.output_interval * (1 + 1e-9) and self.output_interval <= self.duration * (1 + 1e-9)):
            raise ValueError(
                f"output_interval={self.output_interval!r}: must be in [dt, duration] = [{self.dt!r}, {self.duration!r}]"
            )
        if self.settle_time is not None and self.settle_time < self.dt:
            raise ValueError(f"settle_time={self.settle_time!r}: must be >= dt={self.dt!r}")
        self.record_particles = bool(self.record_particles)
        from numba import config

        most = int(config.NUMBA_NUM_THREADS)
        if (
            isinstance(self.threads, bool)
            or not isinstance(self.threads, (int, np.integer))
            or not (1 <= self.threads <= most)
        ):
            raise ValueError(f"threads={self.threads!r}: must be an integer in [1, {most}] (this machine's cores)")
        self.threads = int(self.threads)

    def _validate_initial_positions(self):
        Lx, Ly, Lz = self.box_size
        lo = np.array([self.box_x0 - Lx / 2, -Ly / 2, 0.0])
        hi = np.array([self.box_x0 + Lx / 2, Ly / 2, Lz])
        outside = np.any((self.pos <= lo) | (self.pos >= hi), axis=1)
        if np.any(outside):
            i = int(np.argmax(outside))
            raise ValueError(
                f"pos[{i}]={self.pos[i].tolist()}: particle centre must be inside the box "
                f"{lo.tolist()} .. {hi.tolist()} (box at X=box_x0={self.box_x0})"
            )

    # ------------------------------------------------------------------ derived
    @property
    def flags(self) -> dict:
        """Which effects are on: these select the compiled kernel."""
        return {
            "gravity": self.gravity is not None,
            "friction": self.friction_pp is not None,
            "rolling": self.rolling_pp is not None,
            "damper": self.box_motion == "free" and self.box_damper is not None,
            "drive": self.box_motion == "free" and self.drive_force is not None,
            "box_motion": self.box_motion,
            "settling": self.settle_time is not None,
            "global_damping": self.global_damping,
        }

    @property
    def mass(self) -> np.ndarray:
        return 4.0 / 3.0 * math.pi * self.radius**3 * self.density
