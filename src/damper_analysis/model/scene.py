"""The scene: one validated description of a particle damper (or a verification set-up).

A scene YAML has the sections `container`, `particles`, `contact`, `effects`, `numerics`
(see config/scenes/*.yaml and the JSON schema in workflow/schemas/scene.schema.json, which
is generated from these types). Geometry convention shared by every engine: x is the
vibration direction; with box displacement X the inner region is
x in [X - Lx/2, X + Lx/2], y in [-Ly/2, Ly/2], z in [0, Lz]; gravity acts along -z.

Effects are switched in `effects`; a parameter of an effect that is off is an error, and a
missing parameter of an effect that is on is an error too. Restitution in a scene is the
*achieved* coefficient of a binary collision; each engine adapter maps it to its own input.
Instead of it a scene may give the paper's damping constant (`contact.damping_constant`),
which fixes each contact type's restitution (model/contact_damping.py).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Annotated, Any, Literal, TypeVar

import numpy as np
import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    ValidationInfo,
    field_validator,
    model_validator,
)

from damper_analysis.model import contact_damping
from damper_analysis.model import materials as matlib
from damper_analysis.model.contact_law import Pair
from damper_analysis.model.files import write_text
from damper_analysis.model.materials import Integer, Material, Name, Number, check_raw_number
from damper_analysis.model.overrides import OverrideError, override
from damper_analysis.model.yamlio import YamlError, load_mapping

Positive = Annotated[Number, Field(gt=0)]
Vec3 = tuple[Number, Number, Number]
# The top-level scene key that names a material library file (relative to the scene
# file); read by load_scene, not a field of the scene (whose materials are then inlined).
LIBRARY_KEY = "material_library"


class SceneError(ValueError):
    """A scene that cannot be simulated; the message names the field and what is allowed."""


T = TypeVar("T")


def required(value: T | None, field: str) -> T:
    """An optional field that validation guarantees where it is read (its effect is on, or
    the excitation kind needs it), narrowed from None; a ValueError naming it otherwise."""
    if value is None:
        raise ValueError(f"{field} is not given")
    return value


class _Strict(BaseModel):
    # allow_inf_nan=False: inf and NaN are refused in every number, nested ones included
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
    _raw_numbers = field_validator("*", mode="before")(check_raw_number)


def _resolve_material(value: Any, info: ValidationInfo) -> Any:
    """A material given by name is looked up in the library passed as validation context."""
    if isinstance(value, str):
        lib = (info.context or {}).get("materials") or matlib.library()
        if value not in lib:
            raise ValueError(f"unknown material {value!r}; the library has: {', '.join(sorted(lib))}")
        return lib[value]
    return value


class Excitation(_Strict):
    """How the box moves: held (`fixed`), released from an initial state (`free_decay`),
    driven by a prescribed harmonic displacement X(t) = A sin(2 pi f t) (`harmonic`:
    amplitude A in m), or free on its spring (and damper) and pushed by the force
    F(t) = F0 sin(2 pi f t) (`force`: amplitude F0 in N; an initial displacement and
    velocity may be given), both from the release."""

    kind: Literal["fixed", "free_decay", "harmonic", "force"]
    initial_displacement: Number | None = None
    initial_velocity: Number | None = None
    amplitude: Positive | None = None
    frequency: Positive | None = None

    @model_validator(mode="after")
    def _parameters_match_kind(self) -> Excitation:
        free = {"initial_displacement", "initial_velocity"}
        harmonic = {"amplitude", "frequency"}
        given = {k for k in free | harmonic if getattr(self, k) is not None}
        allowed = {
            "fixed": {"initial_displacement"},
            "free_decay": free,
            "harmonic": harmonic,
            "force": harmonic | free,  # a force-driven box may start moving (e.g. on a steady orbit)
        }[self.kind]
        extra = given - allowed
        if extra:
            raise ValueError(
                f"{', '.join(sorted(extra))} not allowed for kind {self.kind!r} (allowed: {', '.join(sorted(allowed)) or 'none'})"
            )
        if self.kind in ("harmonic", "force") and not harmonic <= given:
            missing = ", ".join(sorted(harmonic - given))
            unit = "m" if self.kind == "harmonic" else "N"
            raise ValueError(f"kind {self.kind!r} needs amplitude ({unit}) and frequency (Hz); missing: {missing}")
        if self.kind == "free_decay" and not given:
            raise ValueError("kind 'free_decay' needs initial_displacement or initial_velocity")
        return self

    @property
    def drives_free_box(self) -> bool:
        """The box is free on its spring: released (`free_decay`) or pushed (`force`)."""
        return self.kind in ("free_decay", "force")

    @property
    def x0(self) -> float:
        return self.initial_displacement or 0.0

    @property
    def v0(self) -> float:
        return self.initial_velocity or 0.0


class Container(_Strict):
    """The box: inner size, wall material, and its SDOF parameters (mass M, spring k, damper C)."""

    inner_size: tuple[Positive, Positive, Positive]
    wall_material: Material
    mass: Positive | None = None
    stiffness: Positive | None = None
    damper: Annotated[Number, Field(ge=0)] | None = None
    excitation: Excitation

    _material = field_validator("wall_material", mode="before")(_resolve_material)

    @property
    def volume(self) -> float:
        lx, ly, lz = self.inner_size
        return lx * ly * lz


class SizeDistribution(_Strict):
    """Diameters drawn uniformly in [min, max] from the packing seed."""

    kind: Literal["uniform"] = "uniform"
    min: Positive
    max: Positive

    @model_validator(mode="after")
    def _ordered(self) -> SizeDistribution:
        if self.max < self.min:
            raise ValueError(f"max {self.max} is below min {self.min}")
        return self


class ParticleGroup(_Strict):
    """Spheres of one material: a fixed diameter or a size distribution; a count, a total
    mass, or explicit positions (verification scenes)."""

    material: Material
    diameter: Positive | None = None
    size_distribution: SizeDistribution | None = None
    count: Annotated[Integer, Field(ge=1)] | None = None
    total_mass: Positive | None = None
    positions: Annotated[list[Vec3], Field(min_length=1)] | None = None
    velocities: list[Vec3] | None = None
    angular_velocities: list[Vec3] | None = None

    _material = field_validator("material", mode="before")(_resolve_material)

    @model_validator(mode="after")
    def _one_of_each(self) -> ParticleGroup:
        if (self.diameter is None) == (self.size_distribution is None):
            raise ValueError("give exactly one of diameter or size_distribution")
        amounts = [k for k in ("count", "total_mass", "positions") if getattr(self, k) is not None]
        if len(amounts) != 1:
            raise ValueError(f"give exactly one of count, total_mass or positions (got {amounts or 'none'})")
        for key in ("velocities", "angular_velocities"):
            values = getattr(self, key)
            if values is not None:
                if self.positions is None:
                    raise ValueError(f"{key} needs explicit positions")
                if len(values) != len(self.positions):
                    raise ValueError(f"{key} has {len(values)} rows but positions has {len(self.positions)}")
        if self.total_mass is not None and self.total_mass < self.mean_mass:
            raise ValueError(
                f"total_mass {self.total_mass:g} kg is below the mass of one sphere ({self.mean_mass:.4g} kg); "
                "give at least one sphere's mass, or a count"
            )
        return self

    @property
    def distribution(self) -> SizeDistribution:
        """The size distribution of a group without a fixed diameter (validation gives one of the two)."""
        if self.size_distribution is None:
            raise ValueError(f"the group has a fixed diameter ({self.diameter}), not a size_distribution")
        return self.size_distribution

    @property
    def mean_diameter(self) -> float:
        if self.diameter is not None:
            return self.diameter
        return 0.5 * (self.distribution.min + self.distribution.max)

    @property
    def max_diameter(self) -> float:
        return self.diameter if self.diameter is not None else self.distribution.max

    @property
    def min_diameter(self) -> float:
        return self.diameter if self.diameter is not None else self.distribution.min

    @property
    def placed_radius(self) -> float:
        """Radius of a sphere at an explicit position (the mean diameter's, for a distribution)."""
        return (self.diameter if self.diameter is not None else self.mean_diameter) / 2

    @property
    def mean_mass(self) -> float:
        """Mass of a sphere of the mean volume (exact for a fixed diameter)."""
        import math

        if self.diameter is not None:
            d3 = self.diameter**3
        else:  # mean of d^3 for d uniform in [a, b]
            a, b = self.distribution.min, self.distribution.max
            d3 = (b**4 - a**4) / (4 * (b - a)) if b > a else a**3
        return self.material.density * math.pi * d3 / 6.0

    @property
    def n(self) -> int:
        """Number of spheres: given, from positions, or the total mass rounded to whole spheres."""
        if self.count is not None:
            return self.count
        if self.positions is not None:
            return len(self.positions)
        assert self.total_mass is not None  # validated: exactly one of count, total_mass, positions
        return max(1, round(self.total_mass / self.mean_mass))


class Particles(_Strict):
    """The fill: one or more groups, placed from a seed (unless positions are given)."""

    seed: Annotated[Integer, Field(ge=0)] = 0
    groups: list[ParticleGroup] = Field(min_length=1)

    @model_validator(mode="before")
    @classmethod
    def _single_group_shorthand(cls, data: Any) -> Any:
        # `particles: {material, diameter, count, seed}` is one group.
        if isinstance(data, dict) and "groups" not in data:
            data = dict(data)
            seed = data.pop("seed", 0)
            return {"seed": seed, "groups": [data]}
        return data

    @property
    def count(self) -> int:
        return sum(g.n for g in self.groups)

    @property
    def total_mass(self) -> float:
        return sum(g.n * g.mean_mass for g in self.groups)

    @property
    def volume(self) -> float:
        return sum(g.n * g.mean_mass / g.material.density for g in self.groups)

    @property
    def placed(self) -> bool:
        return all(g.positions is not None for g in self.groups)


class PairValues(_Strict):
    """A coefficient for particle-particle and particle-wall contacts."""

    particle_particle: Number
    particle_wall: Number


class Restitution(PairValues):
    particle_particle: Annotated[Number, Field(gt=0, le=1)]
    particle_wall: Annotated[Number, Field(gt=0, le=1)]


class Friction(PairValues):
    particle_particle: Annotated[Number, Field(ge=0)]
    particle_wall: Annotated[Number, Field(ge=0)]


class TangentialDamping(PairValues):
    """gamma_s of the paper's eq. 4 per contact type, N s m^-3/2 (force per slip speed and
    per square root of overlap)."""

    particle_particle: Annotated[Number, Field(gt=0)]
    particle_wall: Annotated[Number, Field(gt=0)]


# The tangential laws a scene can ask for (`contact.tangential`; docs/paper.md, "The model"):
#   mindlin          the Hertz-Mindlin law (LIGGGHTS' `tangential history`): an incremental
#                    spring k_t = 8 G* sqrt(R* delta) with a dashpot, capped at mu |f_n|;
#                    static stick. The default.
#   viscous_coulomb  the paper's eq. 4 (Haff-Werner form): f_t = -min(mu |f_n|, gamma_s
#                    |v_t| sqrt(delta)) v_t / |v_t|, v_t the slip velocity of the contact
#                    points; no spring, no stick (a sliding contact creeps).
#   coulomb          the paper's eq. 2: f_t = -mu |f_n| v_t / |v_t| (0 at v_t = 0); no spring.
# mu is `contact.friction` in every law (the paper's mu of eq. 2 and mu_d of eq. 4).
TANGENTIAL_LAWS = ("mindlin", "viscous_coulomb", "coulomb")


class Contact(_Strict):
    """Contact coefficients. The normal damping is given one of two ways: `restitution`,
    the achieved value of a binary collision per contact type, or `damping_constant`, the
    paper's c_n of f_n = k_n delta^(3/2) + c_n delta^(1/4) d(delta)/dt (N s m^-5/4), one
    for every contact, whose restitution then depends on material and size
    (damper_analysis.model.contact_damping). The tangential law is `tangential` (see
    TANGENTIAL_LAWS); `viscous_coulomb` needs `tangential_damping` (gamma_s)."""

    restitution: Restitution | None = None
    damping_constant: Positive | None = None
    friction: Friction | None = None
    rolling_friction: Friction | None = None
    tangential: Literal["mindlin", "viscous_coulomb", "coulomb"] = "mindlin"
    tangential_damping: TangentialDamping | None = None

    @model_validator(mode="after")
    def _one_damping(self) -> Contact:
        if (self.restitution is None) == (self.damping_constant is None):
            raise ValueError("give exactly one of restitution or damping_constant")
        if self.tangential == "viscous_coulomb" and self.tangential_damping is None:
            raise ValueError(
                "contact.tangential 'viscous_coulomb' (the paper's eq. 4) needs contact.tangential_damping "
                "(gamma_s in N s m^-3/2, particle_particle and particle_wall)"
            )
        if self.tangential != "viscous_coulomb" and self.tangential_damping is not None:
            raise ValueError(
                f"contact.tangential_damping is given but contact.tangential is {self.tangential!r}; it belongs "
                "to 'viscous_coulomb' (the paper's eq. 4) only"
            )
        return self


# The global damping a scene can ask for (`effects.global_damping.kind`): the damping of each
# particle's motion that dynamic-relaxation DEM codes add (docs/laws.md, "Global damping"),
# always relative to the box (a damping of the absolute velocity would damp the box's own
# motion through the bed), its reaction on the box:
#   off      none (the default; nothing is simulated)
#   viscous  mass-proportional: F = -alpha m (v - v_box), `coefficient` alpha in 1/s
#   local    Cundall's local (non-viscous) damping, per component:
#            F_k = -alpha_l |F_k| sign(v_k - v_box,k), F the particle's unbalanced force;
#            `coefficient` alpha_l dimensionless, in [0, 1) (PFC's and YADE's `damping`)
GLOBAL_DAMPING_KINDS = ("off", "viscous", "local")


class GlobalDamping(_Strict):
    """A global (dynamic-relaxation) damping of the particles' motion relative to the box
    (GLOBAL_DAMPING_KINDS): `coefficient` is alpha in 1/s (viscous) or alpha_l,
    dimensionless in [0, 1) (local); none when off."""

    kind: Literal["off", "viscous", "local"] = "off"
    coefficient: Number | None = None

    @model_validator(mode="after")
    def _coefficient_of_its_kind(self) -> GlobalDamping:
        c = self.coefficient
        if self.kind == "off":
            if c is not None:
                raise ValueError(
                    f"effects.global_damping.coefficient is {c} but kind is 'off'; remove it or set kind to "
                    "'viscous' (alpha, 1/s) or 'local' (alpha_l, dimensionless)"
                )
        elif c is None:
            raise ValueError(f"effects.global_damping kind {self.kind!r} needs a coefficient")
        elif self.kind == "viscous" and not c > 0:
            raise ValueError(f"effects.global_damping.coefficient {c}: alpha of 'viscous' must be > 0 (1/s)")
        elif self.kind == "local" and not 0 < c < 1:
            raise ValueError(
                f"effects.global_damping.coefficient {c}: alpha_l of 'local' must be in (0, 1) (dimensionless; "
                "1 would cancel every force)"
            )
        return self

    @property
    def on(self) -> bool:
        return self.kind != "off"


class Effects(_Strict):
    """The physics the scene calls for. An effect that is off is not simulated at all."""

    gravity: bool = True
    friction: bool = True
    rolling_resistance: bool = False
    damper: bool = False
    settling: bool = False
    global_damping: GlobalDamping = GlobalDamping()
    # Forcing is not a switch here: it is container.excitation.kind "harmonic" or "force".

    def active(self) -> list[str]:
        """The names of the effects that are on."""
        return [k for k in type(self).model_fields if (v := getattr(self, k)) is True or getattr(v, "on", False)]


class Numerics(_Strict):
    """Time step (absolute, or a fraction of the critical step), duration, output interval."""

    timestep: Positive | None = None
    timestep_fraction: Annotated[Number, Field(gt=0, le=1)] | None = None
    duration: Positive
    output_interval: Positive
    settling_time: Positive | None = None
    max_impact_speed: Positive | None = None
    allow_unstable_timestep: bool = False

    @model_validator(mode="after")
    def _one_step(self) -> Numerics:
        if (self.timestep is None) == (self.timestep_fraction is None):
            raise ValueError("give exactly one of timestep (s) or timestep_fraction (of the critical step)")
        if self.output_interval > self.duration:
            raise ValueError(f"output_interval {self.output_interval} exceeds duration {self.duration}")
        return self


class Scene(_Strict):
    """A whole scene; cross-section rules (effects vs parameters, fit) are checked here."""

    name: Name = "scene"
    description: str | None = None
    assumptions: dict[str, str] | None = None
    container: Container
    particles: Particles
    contact: Contact
    effects: Effects = Effects()
    numerics: Numerics

    @model_validator(mode="after")
    def _consistent(self) -> Scene:
        c, fx, num = self.container, self.effects, self.numerics
        _effect_parameter(fx.friction, "contact.friction", self.contact.friction, "effects.friction")
        _effect_parameter(
            fx.rolling_resistance,
            "contact.rolling_friction",
            self.contact.rolling_friction,
            "effects.rolling_resistance",
        )
        _effect_parameter(fx.damper, "container.damper", c.damper, "effects.damper")
        _effect_parameter(fx.settling, "numerics.settling_time", num.settling_time, "effects.settling")
        if self.contact.tangential != "mindlin" and not fx.friction:
            raise ValueError(
                f"contact.tangential {self.contact.tangential!r} is a friction law; it needs effects.friction "
                "(without friction there is no tangential force)"
            )
        if fx.rolling_resistance and not fx.friction:
            raise ValueError(
                "effects.rolling_resistance needs effects.friction (rolling resistance acts through contact friction)"
            )
        kind, free = c.excitation.kind, c.excitation.drives_free_box
        for key in ("mass", "stiffness"):
            value = getattr(c, key)
            if free and value is None:
                raise ValueError(f"container.{key} is required for excitation kind {kind!r}")
            if not free and value is not None:
                raise ValueError(
                    f"container.{key} is only used with excitation kind 'free_decay' or 'force' (kind is {kind!r})"
                )
        if fx.damper and not free:
            raise ValueError(f"effects.damper acts on a free box; excitation kind is {kind!r}")
        _check_fit(self)
        if self.contact.damping_constant is not None:
            self.damping_restitution()  # refuses a fill it cannot map, or a contact that cannot rebound
        return self

    # Convenience views -------------------------------------------------------------
    @property
    def box_motion(self) -> Literal["fixed", "free", "harmonic"]:
        """How the engines move the box; a force-driven box is a free one (see `drive`)."""
        motion: dict[str, Literal["fixed", "free", "harmonic"]] = {
            "fixed": "fixed",
            "free_decay": "free",
            "harmonic": "harmonic",
            "force": "free",
        }
        return motion[self.container.excitation.kind]

    @property
    def drive(self) -> tuple[float, float] | None:
        """(F0 in N, f in Hz) of the force F0 sin(2 pi f t) on a free box (kind `force`), else None."""
        ex = self.container.excitation
        if ex.kind != "force":
            return None
        return required(ex.amplitude, "container.excitation.amplitude"), required(
            ex.frequency, "container.excitation.frequency"
        )

    @property
    def achieved_restitution(self) -> Restitution:
        """The achieved restitution of every contact type: `contact.restitution`, or the one
        `contact.damping_constant` gives (model/contact_damping.py)."""
        if self.contact.restitution is not None:
            return self.contact.restitution
        return Restitution(**self.damping_restitution())

    def damping_pairs(self) -> dict[str, Pair]:
        """The contact types `contact.damping_constant` maps (particle_particle,
        particle_wall): a fill of one material and one diameter; a ValueError for any other."""
        groups = self.particles.groups
        g = groups[0]
        if len(groups) != 1 or g.diameter is None:
            raise ValueError(
                "contact.damping_constant needs a fill of one material and one diameter (got "
                f"{len(groups)} group(s){'' if g.diameter is not None else ', a size distribution'}): "
                "a restitution per pair of materials and sizes is not taken by the engines yet; "
                "give contact.restitution instead"
            )
        return contact_damping.fill_pairs(g.material, g.diameter, self.container.wall_material)

    def damping_restitution(self) -> dict[str, float]:
        """{particle_particle, particle_wall: achieved restitution} of the damping constant
        (contact_damping.damping_restitution), refusing a contact that cannot rebound."""
        g = self.particles.groups[0]
        fill = f"{g.material.name} spheres of {g.mean_diameter * 1e3:g} mm"
        c_n = float(self.contact.damping_constant or 0.0)
        return contact_damping.damping_restitution(c_n, self.damping_pairs(), fill)

    def damping_mapping(self) -> dict:
        """What the damping constant became, per contact type (sidecars, scene notes)."""
        return contact_damping.damping_mapping(float(self.contact.damping_constant or 0.0), self.damping_pairs())

    @property
    def law_parts(self) -> dict[str, str]:
        """The contact law the scene asks for, part by part (LAMMPS GRANULAR's sub-models):
        normal Hertz with viscous damping; tangential `contact.tangential` (TANGENTIAL_LAWS;
        "off" without friction); rolling the constant directional torque ("off" without
        rolling resistance). Engines declare the variants they take (engines/base.py
        `Capabilities.law`)."""
        fx = self.effects
        return {
            "normal": "hertz",
            "tangential": self.contact.tangential if fx.friction else "off",
            "rolling": "cdt" if fx.rolling_resistance else "off",
        }

    @property
    def shear_history(self) -> bool:
        """Whether the contacts carry a tangential spring (friction on the Hertz-Mindlin law):
        its history is then part of the contact state and of the stored energy."""
        return self.law_parts["tangential"] == "mindlin"

    @property
    def mass_ratio(self) -> float | None:
        m = self.container.mass
        return self.particles.total_mass / m if m else None

    @property
    def fill_fraction(self) -> float:
        return self.particles.volume / self.container.volume

    def digest(self) -> str:
        """A stable hash of the validated scene (materials resolved): same physics, same hash."""
        data = self.model_dump(mode="json")
        if data["contact"]["tangential"] == "mindlin":
            # the default law leaves the hash as it was before the law was a choice (run
            # folders written then still match their recorded scene)
            del data["contact"]["tangential"], data["contact"]["tangential_damping"]
        if data["effects"]["global_damping"]["kind"] == "off":
            del data["effects"]["global_damping"]  # likewise for the scenes without global damping
        text = json.dumps(data, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _effect_parameter(on: bool, field: str, value: Any, switch: str) -> None:
    if on and value is None:
        raise ValueError(f"{switch} is on but {field} is not given")
    if not on and value is not None:
        raise ValueError(f"{field} is given but {switch} is off; remove it or switch the effect on")


# Densest regular packing the placement can build (hexagonal close packing, pi/sqrt(18)).
HCP_FRACTION = 0.7405


def _check_fit(scene: Scene) -> None:
    lx, ly, lz = scene.container.inner_size
    smallest = min(lx, ly, lz)
    for i, g in enumerate(scene.particles.groups):
        if g.max_diameter >= smallest:
            raise ValueError(
                f"particles.groups[{i}] diameter {g.max_diameter} does not fit the container "
                f"(smallest inner size {smallest}); it must be smaller"
            )
        if g.positions is not None:
            r = g.max_diameter / 2
            for j, (x, y, z) in enumerate(g.positions):
                x0 = scene.container.excitation.x0
                if not (
                    x0 - lx / 2 + r <= x <= x0 + lx / 2 - r and -ly / 2 + r <= y <= ly / 2 - r and r <= z <= lz - r
                ):
                    raise ValueError(
                        f"particles.groups[{i}].positions[{j}] = {(x, y, z)} is not inside the container "
                        f"(x in [{x0 - lx / 2 + r:g}, {x0 + lx / 2 - r:g}], y in [{-ly / 2 + r:g}, {ly / 2 - r:g}], z in [{r:g}, {lz - r:g}])"
                    )
    if scene.fill_fraction > HCP_FRACTION:
        raise ValueError(
            f"particles occupy {scene.fill_fraction:.3f} of the container volume; "
            f"spheres cannot fill more than {HCP_FRACTION} (close packing)"
        )
    placed = [g.positions is not None for g in scene.particles.groups]
    if any(placed) and not all(placed):
        raise ValueError("particles.groups: give positions for every group or for none")
    if all(placed):
        _check_no_overlap(scene)


# Explicit positions closer than the sum of the radii by more than this fraction of it
# overlap: a round-off allowance for spheres placed exactly touching.
TOUCH_TOLERANCE = 1e-9


def _check_no_overlap(scene: Scene) -> None:
    """Explicit positions must not overlap each other: an overlap at the start is stored
    contact energy released as a blast (particles at hundreds of m/s), not a physical state.
    (Overlaps with the walls are refused by the inside-the-container test above.)"""
    groups = scene.particles.groups
    placed = [g.positions or [] for g in groups]  # every group has positions (the caller checks)
    pos = np.array([p for ps in placed for p in ps], dtype=np.float64)
    rad = np.array([g.placed_radius for g, ps in zip(groups, placed, strict=True) for _ in ps])
    label = [f"particles.groups[{i}].positions[{j}]" for i, ps in enumerate(placed) for j in range(len(ps))]
    chunk = max(1, 2_000_000 // max(1, len(pos)))  # bounded memory: chunk x N distances at a time
    for lo in range(0, len(pos), chunk):
        hi = min(len(pos), lo + chunk)
        dist = np.linalg.norm(pos[lo:hi, None, :] - pos[None, :, :], axis=2)
        overlap = rad[lo:hi, None] + rad[None, :] - dist
        idx = np.arange(lo, hi)[:, None]
        bad = (overlap > TOUCH_TOLERANCE * (rad[lo:hi, None] + rad[None, :])) & (np.arange(len(pos))[None, :] > idx)
        if bad.any():
            a, b = np.argwhere(bad)[0]
            i, j = lo + int(a), int(b)
            raise ValueError(
                f"{label[i]} = {tuple(pos[i])} and {label[j]} = {tuple(pos[j])} overlap by "
                f"{overlap[a, b]:.3g} m (centres {dist[a, b]:.3g} m apart, radii {rad[i]:g} + {rad[j]:g} m); "
                "explicit positions must not overlap"
            )


# Loading -------------------------------------------------------------------------------


def _format_errors(err: ValidationError, source: str) -> str:
    lines = [f"invalid scene {source}:"]
    for e in err.errors():
        loc = ".".join(str(p) for p in e["loc"]) or "(scene)"
        msg = e["msg"].removeprefix("Value error, ")
        got = e.get("input")
        shown = "" if isinstance(got, dict) or e["type"] in ("value_error", "missing") else f" (got {got!r})"
        lines.append(f"  {loc}: {msg}{shown}")
    return "\n".join(lines)


def scene_from_dict(data: dict, *, source: str = "<dict>", materials_path: Path | None = None) -> Scene:
    """A validated Scene from plain data; raises SceneError naming every bad field.
    Materials by name come from the library file `materials_path` (default: the
    package's own, config/materials.yaml)."""
    try:
        lib = matlib.library(materials_path)
    except (YamlError, matlib.LibraryError) as err:
        raise SceneError(str(err)) from None
    try:
        return Scene.model_validate(data, context={"materials": lib})
    except ValidationError as err:
        raise SceneError(_format_errors(err, source)) from None


def load_scene(path: str | Path, overrides: dict | None = None, *, materials: str | Path | None = None) -> Scene:
    """Read a scene YAML, with optional nested overrides (as a study table applies them).

    Materials given by name come from one library file, never guessed from where the
    scene lies: `materials` if given (the CLI's --materials), else the scene's own
    top-level `material_library:` key (a path relative to the scene file), else the
    package's library (config/materials.yaml)."""
    path = Path(path)
    data = load_mapping(path, "scene", SceneError, prefix=f"invalid scene {path}")
    if overrides:
        try:
            data = override(data, overrides)
        except OverrideError as err:
            raise SceneError(f"invalid scene {path}: {err}") from None
    named = data.pop(LIBRARY_KEY, None)
    if materials is None and named is not None:
        if not isinstance(named, str):
            raise SceneError(f"invalid scene {path}: {LIBRARY_KEY} must be a file path (got {named!r})")
        materials = path.parent / named
    if materials is not None and not Path(materials).is_file():
        raise SceneError(f"scene {path}: material library {materials} does not exist")
    return scene_from_dict(data, source=str(path), materials_path=Path(materials) if materials else None)


def deep_merge(base: dict, extra: dict) -> dict:
    """`base` with `extra` merged in: the one override function
    (damper_analysis.model.overrides.override; dotted keys, list indices, None removes)."""
    return override(base, extra)


def dump_scene(scene: Scene, path: Path) -> None:
    """Write the validated scene (materials inlined) as YAML: the exact input of a run."""
    write_text(path, yaml.safe_dump(scene.model_dump(mode="json", exclude_none=True), sort_keys=False))
