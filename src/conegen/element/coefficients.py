"""The generated coefficient tables and kernel metadata (generated/coefficients.json).

The one source of what the element's matrices are: their names (``MATRIX_NAMES``,
``VECTOR_NAMES``, in the derivation's order), and per matrix (``load_tables()[name]``)
the kernel's function name, inputs and output shape, the magnitude factors of the
range check, and the exact table. Each table is a prefactor M = constant * l^p / D
and, per nonzero entry, a power of l and integer coefficients over the matrix's
monomials (1, a1, a2 or 1, d1..d4; for Qc, Qs the eccentricities times those).
Python integers keep the tables exact for the audit; the upper triangle is filled
from the stored lower one by the matrix's symmetry.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from functools import lru_cache

from ..generated import COEFFICIENTS

#: One exact entry: power of l beyond the prefactor, and integer coefficients.
ExactEntry = tuple[int, tuple[int, ...]]


@dataclass(frozen=True)
class ElementTable:
    """One generated matrix or vector: its kernel and its exact coefficient table."""

    name: str
    title: str
    symmetry: str  # "symmetric", "skew" or "vector"
    constant: str
    l_power: int
    denominator: int
    monomials: tuple[str, ...]
    entries: dict[tuple[int, int], ExactEntry]  # 1-based (row, col), every nonzero entry
    function: str  # the kernel's name in generated/kernels.py (C: conegen_<function>)
    inputs: tuple[str, ...]  # the kernel's inputs, in signature order
    shape: tuple[int, ...]  # one element's output: (12, 12) or (12,)
    magnitude_factors: tuple[str, ...]  # see ``magnitudes``

    @property
    def is_vector(self) -> bool:
        return self.symmetry == "vector"

    @property
    def size(self) -> int:
        """Doubles of one element's output (144 or 12)."""
        return math.prod(self.shape)

    def get(self, row: int, col: int = 1) -> ExactEntry | None:
        return self.entries.get((row, col))


def _table(name: str, data: dict) -> ElementTable:
    entries: dict[tuple[int, int], ExactEntry] = {}
    sign = {"symmetric": 1, "skew": -1}.get(data["symmetry"])
    for row, col, l_power, coefficients in data["entries"]:
        entries[(row, col)] = (l_power, tuple(coefficients))
        if sign is not None and row != col:
            entries[(col, row)] = (l_power, tuple(sign * c for c in coefficients))
    prefactor, kernel = data["prefactor"], data["kernel"]
    return ElementTable(
        name=name,
        title=data["title"],
        symmetry=data["symmetry"],
        constant=prefactor["constant"],
        l_power=prefactor["l_power"],
        denominator=prefactor["denominator"],
        monomials=tuple(data["monomials"]),
        entries=entries,
        function=kernel["function"],
        inputs=tuple(kernel["inputs"]),
        shape=tuple(kernel["shape"]),
        magnitude_factors=tuple(kernel["magnitude_factors"]),
    )


@lru_cache(maxsize=1)
def raw_tables() -> dict:
    with open(COEFFICIENTS, encoding="utf-8") as handle:
        return json.load(handle)


@lru_cache(maxsize=1)
def load_tables() -> dict[str, ElementTable]:
    """Every matrix and vector of the element, by name (MT, MR, G, KB, ...)."""
    return {name: _table(name, data) for name, data in raw_tables()["matrices"].items()}


DOF_NAMES: tuple[str, ...] = tuple(d["name"] for d in raw_tables()["dofs"])
#: The generated matrices and vectors, in the derivation's order.
MATRIX_NAMES: tuple[str, ...] = tuple(name for name, t in load_tables().items() if not t.is_vector)
VECTOR_NAMES: tuple[str, ...] = tuple(name for name, t in load_tables().items() if t.is_vector)
