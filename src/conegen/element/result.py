"""``ElementMatrices``: the element matrices of a batch, by name, read-only.

The names are the generated ones (``coefficients.MATRIX_NAMES``, ``VECTOR_NAMES``)
and the sums derived from them (``DERIVED``: KC = KCB + KCS).
"""

from __future__ import annotations

import functools
import operator
from collections.abc import Iterator, Mapping

import numpy as np

from .coefficients import MATRIX_NAMES, VECTOR_NAMES

#: Sums of generated matrices, by name: KC = KCB + KCS, the circulation matrix.
DERIVED: dict[str, tuple[str, ...]] = {"KC": ("KCB", "KCS")}
#: Every name a result can hold.
ALL_NAMES: tuple[str, ...] = MATRIX_NAMES + VECTOR_NAMES + tuple(DERIVED)


def kernels_for(name: str) -> tuple[str, ...]:
    """The generated matrices a name is made of: its parts if derived, else itself."""
    return DERIVED.get(name, (name,))


def sum_of(arrays: dict[str, np.ndarray], name: str) -> np.ndarray:
    """A derived matrix from its parts in ``arrays`` (a new array)."""
    return functools.reduce(operator.add, (arrays[part] for part in DERIVED[name]))


class ElementMatrices(Mapping):
    """Matrices (N, d, d) and vectors (N, d) by name, read-only; ``dofs`` names the d DOFs.

    Names: the generated matrices and vectors (``MATRIX_NAMES``, ``VECTOR_NAMES``; the
    vectors Qc, Qs per unit Omega^2) and the ``DERIVED`` sums (KC = KCB + KCS: stored
    when requested by name, else formed on each access from its parts). ``condensed``
    is True for Nelson's 8-DOF form. A name that was not computed raises KeyError
    saying how to request it.
    """

    __slots__ = ("_arrays", "_dofs", "_condensed", "_n")

    def __init__(self, arrays: dict[str, np.ndarray], dofs: tuple[str, ...], condensed: bool, n: int):
        for array in arrays.values():
            array.setflags(write=False)
        self._arrays = dict(arrays)
        self._dofs = tuple(dofs)
        self._condensed = bool(condensed)
        self._n = int(n)

    @property
    def dofs(self) -> tuple[str, ...]:
        return self._dofs

    @property
    def condensed(self) -> bool:
        return self._condensed

    @property
    def n(self) -> int:
        return self._n

    def _derivable(self) -> list[str]:
        """The derived sums not stored but formed from stored parts on access."""
        return [name for name, parts in DERIVED.items()
                if name not in self._arrays and all(part in self._arrays for part in parts)]

    def __getitem__(self, name: str) -> np.ndarray:
        if name in self._arrays:
            return self._arrays[name]
        if name in self._derivable():
            total = sum_of(self._arrays, name)
            total.setflags(write=False)
            return total
        if name in ALL_NAMES:
            raise KeyError(f"{name} was not computed: request it with element_matrices(..., names=(..., {name!r}))")
        raise KeyError(f"unknown matrix {name!r}: expected one of {', '.join(ALL_NAMES)}")

    def _names(self) -> list[str]:
        return list(self._arrays) + self._derivable()

    def __contains__(self, name: object) -> bool:
        return name in self._names()

    def __iter__(self) -> Iterator[str]:
        return iter(self._names())

    def __len__(self) -> int:
        return len(self._names())

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ElementMatrices):
            return NotImplemented
        return (self._dofs == other._dofs and self._names() == other._names()
                and all(np.array_equal(self[k], other[k]) for k in self._names()))

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"ElementMatrices(n={self._n}, dofs={len(self._dofs)}, names={self._names()})"
