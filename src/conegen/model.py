"""Rotor models: shaft segments of conical elements, disks, bearings and seals, point
masses, supports, unbalances, internal damping and axial load (the model layer).

A ``Rotor`` is a chain of nodes 0..N from the left end: each ``Segment`` (conical
or cylindrical, hollow or solid) is meshed into equal elements; node k joins
element k - 1 and element k. Everything else sits at a node (a global index), or,
for a ``DistributedUnbalance``, along a segment (the paper's linearly varying
mass-centre eccentricity, its vectors Qc and Qs). SI units throughout; angles in
radians (the TOML files take degrees, ``conegen.model_file``).

Shear coordinates (Thomas, Wilson & Wilson 1973) are held one of two ways:
``"condensed"`` (statically condensed per element: Nelson's 8 DOF, as ROSS) or
``"nodal"`` (kept as DOFs, shared between two elements only where the shear
strain is continuous; see ``Rotor.shear_breaks``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np

from .element import Cone, Material
from .element import InvalidInputType

ShearForm = Literal["nodal", "condensed"]
#: Lateral DOFs of a node, in order: translations v, w and rotations B, Gamma (the element's).
NODE_DOFS = ("v", "w", "B", "Gamma")
#: Shear coordinates of a node side, in order (the element's beta, gamma).
SHEAR_DOFS = ("beta", "gamma")


def _number(owner: str, key: str, value, *, positive: bool = False, nonnegative: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InvalidInputType(f"{owner}: {key} must be a number, got {type(value).__name__} {value!r}")
    number = float(value)
    if not math.isfinite(number):
        raise ValueError(f"{owner}: {key} must be finite ({number!r})")
    if positive and number <= 0:
        raise ValueError(f"{owner}: {key} must be > 0 ({number!r})")
    if nonnegative and number < 0:
        raise ValueError(f"{owner}: {key} must be >= 0 ({number!r})")
    return number


def _node(owner: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InvalidInputType(f"{owner}: node must be an integer, got {type(value).__name__} {value!r}")
    return int(value)


@dataclass(frozen=True)
class ShaftMaterial:
    """Elastic modulus E, shear modulus G, density rho; internal damping: viscous eta_v (s)
    and hysteretic loss factor eta_h (Zorzi & Nelson 1977)."""

    name: str
    E: float
    G: float
    rho: float
    eta_v: float = 0.0
    eta_h: float = 0.0

    def __post_init__(self) -> None:
        owner = f"material {self.name!r}"
        for key in ("E", "G", "rho"):
            object.__setattr__(self, key, _number(owner, key, getattr(self, key), positive=True))
        for key in ("eta_v", "eta_h"):
            object.__setattr__(self, key, _number(owner, key, getattr(self, key), nonnegative=True))

    @classmethod
    def from_nu(cls, name: str, E: float, nu: float, rho: float, **damping: float) -> ShaftMaterial:
        nu = _number(f"material {name!r}", "nu", nu)
        if not -1.0 < nu < 0.5:
            raise ValueError(f"material {name!r}: nu must lie in (-1, 0.5) ({nu!r})")
        return cls(name, E, E / (2.0 * (1.0 + nu)), rho, **damping)

    @property
    def nu(self) -> float:
        return self.E / (2.0 * self.G) - 1.0


def hollow_circle_shear_factor(nu: float, inner_over_outer: float | np.ndarray) -> float | np.ndarray:
    """Timoshenko shear factor of a hollow circle, Cowper (1966):
    k = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2), m = r/R;
    6 (1 + nu) / (7 + 6 nu) for a solid circle."""
    m2 = np.square(inner_over_outer)
    return 6 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)


def _pair(owner: str, key: str, value) -> tuple[float, float]:
    if isinstance(value, (list, tuple, np.ndarray)):
        if len(value) != 2:
            raise ValueError(f"{owner}: {key} must be a number or [left, right], got {len(value)} values")
        return (_number(owner, key, value[0], nonnegative=True), _number(owner, key, value[1], nonnegative=True))
    number = _number(owner, key, value, nonnegative=True)
    return number, number


@dataclass(frozen=True)
class Segment:
    """A shaft segment: length, outer and inner diameters at its left and right ends (linear
    in between), material, number of equal elements, shear factor (None: Cowper's formula
    at each element's mid-length) and constant axial load P (> 0 in tension)."""

    length: float
    outer_diameter: tuple[float, float]
    inner_diameter: tuple[float, float]
    material: ShaftMaterial
    elements: int
    shear_factor: float | None = None
    axial_load: float = 0.0
    label: str = "segment"

    def __post_init__(self) -> None:
        owner = self.label
        object.__setattr__(self, "length", _number(owner, "length", self.length, positive=True))
        object.__setattr__(self, "outer_diameter", _pair(owner, "outer_diameter", self.outer_diameter))
        object.__setattr__(self, "inner_diameter", _pair(owner, "inner_diameter", self.inner_diameter))
        if not isinstance(self.material, ShaftMaterial):
            raise InvalidInputType(f"{owner}: material must be a ShaftMaterial")
        if isinstance(self.elements, bool) or not isinstance(self.elements, (int, np.integer)) or self.elements < 1:
            raise ValueError(f"{owner}: elements must be a positive integer ({self.elements!r})")
        object.__setattr__(self, "elements", int(self.elements))
        if self.shear_factor is not None:
            object.__setattr__(self, "shear_factor", _number(owner, "shear_factor", self.shear_factor, positive=True))
        object.__setattr__(self, "axial_load", _number(owner, "axial_load", self.axial_load))
        for end, (inner, outer) in zip(("left", "right"), zip(self.inner_diameter, self.outer_diameter)):
            if not (inner < outer or inner == outer == 0.0):
                raise ValueError(f"{owner}: inner_diameter ({inner!r}) must be below outer_diameter "
                                 f"({outer!r}) at the {end} end")
        if self.outer_diameter == (0.0, 0.0):
            raise ValueError(f"{owner}: outer_diameter is zero at both ends")

    def cones(self) -> Cone:
        """The segment's elements (radii linear along the segment)."""
        xi = np.linspace(0.0, 1.0, self.elements + 1)
        outer = (self.outer_diameter[0] + (self.outer_diameter[1] - self.outer_diameter[0]) * xi) / 2
        inner = (self.inner_diameter[0] + (self.inner_diameter[1] - self.inner_diameter[0]) * xi) / 2
        return Cone(inner[:-1], outer[:-1], inner[1:], outer[1:], self.length / self.elements)

    def shear_factors(self) -> np.ndarray:
        if self.shear_factor is not None:
            return np.full(self.elements, self.shear_factor)
        xi = (np.arange(self.elements) + 0.5) / self.elements
        outer = self.outer_diameter[0] + (self.outer_diameter[1] - self.outer_diameter[0]) * xi
        inner = self.inner_diameter[0] + (self.inner_diameter[1] - self.inner_diameter[0]) * xi
        return hollow_circle_shear_factor(self.material.nu, np.where(outer > 0, inner / np.where(outer > 0, outer, 1), 0))


@dataclass(frozen=True)
class Disk:
    """A rigid disk at a node: mass, polar and diametral moments of inertia (kg, kg m^2)."""

    node: int
    mass: float
    polar_inertia: float
    diametral_inertia: float
    label: str = "disk"

    def __post_init__(self) -> None:
        object.__setattr__(self, "node", _node(self.label, self.node))
        for key in ("mass", "polar_inertia", "diametral_inertia"):
            object.__setattr__(self, key, _number(self.label, key, getattr(self, key), nonnegative=True))


@dataclass(frozen=True)
class PointMass:
    """A translational mass at a node (kg)."""

    node: int
    mass: float
    label: str = "point_mass"

    def __post_init__(self) -> None:
        object.__setattr__(self, "node", _node(self.label, self.node))
        object.__setattr__(self, "mass", _number(self.label, "mass", self.mass, nonnegative=True))


@dataclass(frozen=True)
class Bearing:
    """A linear bearing or seal at a node: stiffness and damping 2x2 in (v, w), N/m and N s/m.

    ``stiffness`` and ``damping`` are arrays (2, 2), or (S, 2, 2) tabulated at the S
    increasing ``speeds`` (rad/s) and interpolated linearly in speed (held constant
    outside the table). ``kind`` is "bearing" or "seal" (the same physics).
    """

    node: int
    stiffness: np.ndarray
    damping: np.ndarray
    speeds: np.ndarray | None = None
    kind: str = "bearing"
    label: str = "bearing"

    def __post_init__(self) -> None:
        object.__setattr__(self, "node", _node(self.label, self.node))
        table = self.speeds is not None
        shape = (2, 2) if not table else None
        for key in ("stiffness", "damping"):
            array = np.array(getattr(self, key), dtype=float)
            if table:
                if array.ndim == 2:
                    array = np.broadcast_to(array, (len(self.speeds), 2, 2)).copy()
                if array.shape != (len(self.speeds), 2, 2):
                    raise ValueError(f"{self.label}: {key} must be (speeds, 2, 2), got shape {array.shape}")
            elif array.shape != shape:
                raise ValueError(f"{self.label}: {key} must be 2x2, got shape {array.shape}")
            if not np.isfinite(array).all():
                raise ValueError(f"{self.label}: {key} must be finite")
            array.setflags(write=False)
            object.__setattr__(self, key, array)
        if table:
            speeds = np.array(self.speeds, dtype=float)
            if speeds.ndim != 1 or speeds.size < 1 or not np.isfinite(speeds).all() or np.any(np.diff(speeds) <= 0):
                raise ValueError(f"{self.label}: speeds must be finite and strictly increasing")
            speeds.setflags(write=False)
            object.__setattr__(self, "speeds", speeds)
        if self.kind not in ("bearing", "seal"):
            raise ValueError(f"{self.label}: kind must be 'bearing' or 'seal' ({self.kind!r})")

    def coefficients(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """(stiffness, damping) 2x2 at a spin speed (rad/s)."""
        if self.speeds is None:
            return self.stiffness, self.damping
        def at(table):
            return np.array([[np.interp(speed, self.speeds, table[:, r, c]) for c in range(2)] for r in range(2)])
        return at(self.stiffness), at(self.damping)


@dataclass(frozen=True)
class Support:
    """Fixed lateral DOFs of a node: a subset of ("v", "w", "B", "Gamma")."""

    node: int
    fixed: tuple[str, ...]
    label: str = "support"

    def __post_init__(self) -> None:
        object.__setattr__(self, "node", _node(self.label, self.node))
        fixed = tuple(self.fixed) if not isinstance(self.fixed, str) else (self.fixed,)
        unknown = [d for d in fixed if d not in NODE_DOFS]
        if unknown or not fixed:
            raise ValueError(f"{self.label}: fixed must name some of {list(NODE_DOFS)}, got {list(fixed)}")
        object.__setattr__(self, "fixed", tuple(d for d in NODE_DOFS if d in fixed))


@dataclass(frozen=True)
class Unbalance:
    """A nodal unbalance: magnitude m e (kg m) at phase angle (rad) from the v axis."""

    node: int
    magnitude: float
    phase: float = 0.0
    label: str = "unbalance"

    def __post_init__(self) -> None:
        object.__setattr__(self, "node", _node(self.label, self.node))
        object.__setattr__(self, "magnitude", _number(self.label, "magnitude", self.magnitude, nonnegative=True))
        object.__setattr__(self, "phase", _number(self.label, "phase", self.phase))


@dataclass(frozen=True)
class DistributedUnbalance:
    """Mass-centre eccentricity varying linearly along a segment (the paper's Qc, Qs):
    eccentricity (m) and phase (rad) at the segment's left and right ends."""

    segment: int
    eccentricity: tuple[float, float]
    phase: tuple[float, float] = (0.0, 0.0)
    label: str = "distributed_unbalance"

    def __post_init__(self) -> None:
        if isinstance(self.segment, bool) or not isinstance(self.segment, (int, np.integer)):
            raise InvalidInputType(f"{self.label}: segment must be an integer")
        object.__setattr__(self, "segment", int(self.segment))
        object.__setattr__(self, "eccentricity", _pair(self.label, "eccentricity", self.eccentricity))
        phase = self.phase if isinstance(self.phase, (list, tuple, np.ndarray)) else (self.phase, self.phase)
        if len(phase) != 2:
            raise ValueError(f"{self.label}: phase must be a number or [left, right]")
        object.__setattr__(self, "phase", tuple(_number(self.label, "phase", p) for p in phase))


@dataclass(frozen=True)
class Rotor:
    """A rotor: segments from the left end, and what sits on its nodes."""

    segments: tuple[Segment, ...]
    disks: tuple[Disk, ...] = ()
    bearings: tuple[Bearing, ...] = ()
    point_masses: tuple[PointMass, ...] = ()
    supports: tuple[Support, ...] = ()
    unbalances: tuple[Unbalance, ...] = ()
    distributed_unbalances: tuple[DistributedUnbalance, ...] = ()
    shear: ShearForm = "nodal"
    name: str = "rotor"

    def __post_init__(self) -> None:
        for key in ("segments", "disks", "bearings", "point_masses", "supports", "unbalances",
                    "distributed_unbalances"):
            object.__setattr__(self, key, tuple(getattr(self, key)))
        if not self.segments:
            raise ValueError("rotor: at least one shaft segment")
        if self.shear not in ("nodal", "condensed"):
            raise ValueError(f"model: shear must be 'nodal' or 'condensed' ({self.shear!r})")
        nodes = self.n_nodes
        for item in (*self.disks, *self.bearings, *self.point_masses, *self.supports, *self.unbalances):
            if not 0 <= item.node < nodes:
                raise ValueError(f"{item.label}: node {item.node} is out of range (0..{nodes - 1})")
        for item in self.distributed_unbalances:
            if not 0 <= item.segment < len(self.segments):
                raise ValueError(f"{item.label}: segment {item.segment} is out of range "
                                 f"(0..{len(self.segments) - 1})")

    @property
    def n_elements(self) -> int:
        return sum(s.elements for s in self.segments)

    @property
    def n_nodes(self) -> int:
        return self.n_elements + 1

    @cached_property
    def element_segment(self) -> np.ndarray:
        """Segment index of each element."""
        return np.repeat(np.arange(len(self.segments)), [s.elements for s in self.segments])

    @cached_property
    def node_positions(self) -> np.ndarray:
        """Axial position of each node (m), 0 at the left end."""
        steps = np.concatenate([np.full(s.elements, s.length / s.elements) for s in self.segments])
        return np.concatenate([[0.0], np.cumsum(steps)])

    @property
    def length(self) -> float:
        return float(self.node_positions[-1])

    @cached_property
    def cones(self) -> Cone:
        parts = [s.cones() for s in self.segments]
        return Cone(*(np.concatenate([getattr(c, k) for c in parts]) for k in ("ri", "Ri", "rj", "Rj", "length")))

    @cached_property
    def materials(self) -> Material:
        """Per-element material of the element API (E, G, rho, shear factor)."""
        seg = [s for s in self.segments for _ in range(s.elements)]
        return Material([s.material.E for s in seg], [s.material.G for s in seg],
                        [s.material.rho for s in seg], np.concatenate([s.shear_factors() for s in self.segments]))

    def element_values(self, key: str) -> np.ndarray:
        """Per-element eta_v, eta_h or axial_load."""
        if key == "axial_load":
            return np.repeat([s.axial_load for s in self.segments], [s.elements for s in self.segments])
        return np.repeat([getattr(s.material, key) for s in self.segments], [s.elements for s in self.segments])

    @cached_property
    def shear_breaks(self) -> frozenset[int]:
        """Interior nodes where the shear strain may jump, so that nodal shear coordinates
        are not shared: a jump of k G A between segments (of section, material or shear
        factor; a change of taper alone keeps A continuous), of axial load, and any node
        with a disk, bearing, seal, point mass or support (a point force)."""
        breaks = {item.node for item in (*self.disks, *self.bearings, *self.point_masses, *self.supports)}
        node = 0
        for left, right in zip(self.segments, self.segments[1:]):
            node += left.elements
            smooth = (left.material == right.material and left.outer_diameter[1] == right.outer_diameter[0]
                      and left.inner_diameter[1] == right.inner_diameter[0]
                      and left.shear_factor == right.shear_factor and left.axial_load == right.axial_load)
            if not smooth:
                breaks.add(node)
        return frozenset(b for b in breaks if 0 < b < self.n_nodes - 1)

