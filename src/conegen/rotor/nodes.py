"""Node elements of a rotor: what sits at one node (disks, point masses, bearings and seals,
supports, nodal unbalances). Bearings and seals follow the ``BearingLaw`` protocol, so that a new
law is one class."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from ..units import check_speeds
from . import values

#: Lateral DOFs of a node, in order: translations v, w and rotations B, Gamma (the element's).
NODE_DOFS = ("v", "w", "B", "Gamma")


@dataclass(frozen=True)
class Disk:
    """A rigid disk at a node: mass, polar and diametral moments of inertia (kg, kg m^2)."""

    node: int
    mass: float
    polar_inertia: float
    diametral_inertia: float
    label: str = "disk"

    def __post_init__(self) -> None:
        object.__setattr__(self, "node", values.node(self.label, self.node))
        for key in ("mass", "polar_inertia", "diametral_inertia"):
            object.__setattr__(self, key, values.coefficient(self.label, key, getattr(self, key), nonnegative=True))


@dataclass(frozen=True)
class PointMass:
    """A translational mass at a node (kg)."""

    node: int
    mass: float
    label: str = "point_mass"

    def __post_init__(self) -> None:
        object.__setattr__(self, "node", values.node(self.label, self.node))
        object.__setattr__(self, "mass", values.coefficient(self.label, "mass", self.mass, nonnegative=True))


@runtime_checkable
class BearingLaw(Protocol):
    """A node element acting between a node and the ground on its translations (v, w): what a
    bearing or a seal is to the system layer. A new bearing or seal law is one class with these
    members (its numbers checked in its ``__post_init__`` with this module's validators); the
    system stamps its blocks (``conegen.rotor.stamp``) and every analysis sees it."""

    node: int
    label: str

    def coefficients(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """(stiffness, damping): 2x2 arrays on (v, w) at a spin speed (rad/s), N/m and N s/m."""
        ...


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
        object.__setattr__(self, "node", values.node(self.label, self.node))
        table = self.speeds is not None
        if table:
            speeds = check_speeds(self.speeds, f"{self.label}: speeds (rad/s; speed_rpm in a model file)")
            speeds.setflags(write=False)
            object.__setattr__(self, "speeds", speeds)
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
            values.check_magnitudes(self.label, key, array, _coefficient_name(key, table))
            array.setflags(write=False)
            object.__setattr__(self, key, array)
        if self.kind not in ("bearing", "seal"):
            raise ValueError(f"{self.label}: kind must be 'bearing' or 'seal' ({self.kind!r})")

    def coefficients(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """(stiffness, damping) 2x2 at a spin speed (rad/s)."""
        if self.speeds is None:
            return self.stiffness, self.damping
        def at(table):
            return np.array([[np.interp(speed, self.speeds, table[:, r, c]) for c in range(2)] for r in range(2)])
        return at(self.stiffness), at(self.damping)


def _coefficient_name(key: str, table: bool):
    """The model file's name of an entry of a bearing's ``stiffness`` or ``damping`` (kvw, or
    cvv[2]: at the third tabulated speed), from its index."""
    def name(index: tuple[int, ...]) -> str:
        row, column = index[-2:]
        term = f"{'kc'[key == 'damping']}{'vw'[row]}{'vw'[column]}"
        return f"{term}[{index[0]}]" if table else term
    return name


@dataclass(frozen=True)
class Support:
    """Fixed lateral DOFs of a node: a subset of ("v", "w", "B", "Gamma")."""

    node: int
    fixed: tuple[str, ...]
    label: str = "support"

    def __post_init__(self) -> None:
        object.__setattr__(self, "node", values.node(self.label, self.node))
        fixed = self.fixed
        if (not isinstance(fixed, (list, tuple)) or not fixed or not all(isinstance(d, str) for d in fixed)):
            raise ValueError(f"{self.label}: fixed must be a non-empty array of strings (some of "
                             f"{', '.join(NODE_DOFS)}), got {values.kind(fixed)} {values.show(fixed)}")
        unknown = [d for d in fixed if d not in NODE_DOFS]
        if unknown:
            raise ValueError(f"{self.label}: fixed names an unknown DOF {unknown[0]!r} (allowed: {', '.join(NODE_DOFS)})")
        if len(set(fixed)) != len(fixed):
            raise ValueError(f"{self.label}: fixed names a DOF twice: {values.show(list(fixed))}")
        object.__setattr__(self, "fixed", tuple(d for d in NODE_DOFS if d in fixed))


@dataclass(frozen=True)
class Unbalance:
    """A nodal unbalance: magnitude m e (kg m) at phase angle (rad) from the v axis."""

    node: int
    magnitude: float
    phase: float = 0.0
    label: str = "unbalance"

    def __post_init__(self) -> None:
        object.__setattr__(self, "node", values.node(self.label, self.node))
        object.__setattr__(self, "magnitude", values.coefficient(self.label, "magnitude", self.magnitude,
                                                                 nonnegative=True))
        object.__setattr__(self, "phase", values.number(self.label, "phase", self.phase))
