"""Geometry and material of a batch of elements: ``Cone`` and ``Material``, validated and read-only.

Both copy and validate their inputs (``validate``: the errors name the field and the
element) and keep the extremes of their magnitudes for the range check
(``magnitudes``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .magnitudes import extremes, geometry_extremes
from .validate import batch_length, frozen, real_array, require, require_finite


@dataclass(frozen=True, init=False, eq=False)
class Cone:
    """Linearly tapered hollow circular elements: radii at s = 0 (ri, Ri) and s = l (rj, Rj).

    Scalars or 1-D arrays (broadcast to one length N; N = 0 is an empty batch).
    An end may close to a point (r = R = 0); otherwise the inner radius is below
    the outer one. Indexing (``cones[k]``, slices, integer arrays, boolean masks)
    follows NumPy and returns a Cone.
    """

    ri: np.ndarray
    Ri: np.ndarray
    rj: np.ndarray
    Rj: np.ndarray
    length: np.ndarray

    def __init__(self, ri, Ri, rj, Rj, length):
        fields = {"ri": ri, "Ri": Ri, "rj": rj, "Rj": Rj, "length": length}
        arrays = {k: real_array(f"Cone.{k}", v) for k, v in fields.items()}
        n = batch_length("Cone.", arrays)
        for k, a in arrays.items():
            a = frozen(np.broadcast_to(a, (n,)))
            require_finite(f"Cone.{k}", a)
            object.__setattr__(self, k, a)
        for inner, outer in (("ri", "Ri"), ("rj", "Rj")):
            r, R = getattr(self, inner), getattr(self, outer)
            require(f"Cone.{inner}", r, r >= 0, "must be >= 0")
            closed = (R == 0) & (r == 0)
            require(f"Cone.{inner}", r, (r < R) | closed,
                     f"the inner radius must be below Cone.{outer} (or both 0 at a closed end)")
        both_closed = (self.Ri == 0) & (self.Rj == 0)
        require("Cone.Ri", self.Ri, ~both_closed, "both ends have zero area")
        require("Cone.length", self.length, self.length > 0, "must be > 0")

    @property
    def n(self) -> int:
        return self.length.shape[0]

    @cached_property
    def magnitudes(self) -> np.ndarray:
        """Extremes of the batch's length, area and radius (``magnitudes``)."""
        return geometry_extremes(self.ri, self.Ri, self.rj, self.Rj, self.length)

    def __len__(self) -> int:
        return self.n

    @classmethod
    def cylinder(cls, r, R, length) -> Cone:
        return cls(r, R, r, R, length)

    def __getitem__(self, index) -> Cone:
        if isinstance(index, (bool, np.bool_)):
            raise IndexError("Cone index: a single boolean is not an element index (use a mask array)")
        if not isinstance(index, slice):
            selection = np.arange(self.n)[index]  # NumPy's rules and IndexError messages
            if selection.ndim > 1:
                raise IndexError(f"Cone index: selects a {selection.ndim}-D set of elements")
            index = np.atleast_1d(selection)
        part = object.__new__(Cone)
        for k in ("ri", "Ri", "rj", "Rj", "length"):
            object.__setattr__(part, k, frozen(getattr(self, k)[index]))
        return part

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Cone):
            return NotImplemented
        return all(np.array_equal(getattr(self, k), getattr(other, k))
                   for k in ("ri", "Ri", "rj", "Rj", "length"))


@dataclass(frozen=True, init=False, eq=False)
class Material:
    """Elastic modulus E, shear modulus G, density rho and Timoshenko shear factor k.

    Scalars or 1-D arrays of one length (per element), copied and validated.
    """

    E: np.ndarray
    G: np.ndarray
    rho: np.ndarray
    shear_factor: np.ndarray

    def __init__(self, E, G, rho, shear_factor):
        fields = {"E": E, "G": G, "rho": rho, "shear_factor": shear_factor}
        arrays = {k: real_array(f"Material.{k}", v) for k, v in fields.items()}
        batch_length("Material.", arrays)  # one length (or 1) for all fields
        for k, a in arrays.items():
            require_finite(f"Material.{k}", a)
            require(f"Material.{k}", a, a > 0, "must be > 0")
            object.__setattr__(self, k, frozen(a))

    @cached_property
    def magnitudes(self) -> np.ndarray:
        """Extremes of rho, E and G k (``magnitudes``; a product beyond double precision shows as
        inf or 0, and the range check then names its factor, without a warning)."""
        with np.errstate(over="ignore", under="ignore"):
            return extremes(self.rho, self.E, self.G * self.shear_factor)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Material):
            return NotImplemented
        return all(np.array_equal(getattr(self, k), getattr(other, k))
                   for k in ("E", "G", "rho", "shear_factor"))
