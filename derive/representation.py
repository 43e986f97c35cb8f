"""Prefactor and integer-coefficient polynomials, and the paper's array format.

Each matrix is written as the paper's appendix writes it: a prefactor
M = (physical constant) l^p / D, then every nonzero entry as M l^k times a
polynomial with integer coefficients in the section coefficients (a1, a2 or
d1..d4; for the unbalance vectors, the end eccentricities times those).
D = (n + 1)! for the highest power n of xi in the term's integrands, the
convention the printed coefficients follow (9! for the masses, 7! for the
unbalance; the printed prefactor lines themselves are illegible, see ``conegen audit``);
p is the lowest power of l over the entries.

``groups`` gathers entries equal up to sign, the array format's
"(5,1) = (6,2) = -(2,2) = ...": members in column-major order of the stored
triangle, groups in the order of their first member.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property

import sympy as sp

from . import energy
from .energy import Term
from .kinematics import N_DOF
from .moments import element_integrals, integrand_degree, to_matrix
from .section import AREA_COEFFICIENTS, INERTIA_COEFFICIENTS


@dataclass(frozen=True)
class Entry:
    row: int  # 1-based
    col: int  # 1-based; 1 for a vector
    l_power: int  # power of l beyond the prefactor's
    coefficients: tuple[int, ...]  # over the matrix's monomials


@dataclass(frozen=True)
class Member:
    sign: int
    row: int
    col: int


@dataclass(frozen=True)
class Group:
    members: tuple[Member, ...]
    entry: Entry  # the value of the first member (sign +1)


def _section_parameters(term: Term) -> tuple[sp.Symbol, ...]:
    return {"area": AREA_COEFFICIENTS, "inertia": INERTIA_COEFFICIENTS}.get(term.section, ())


class ElementMatrix:
    """One matrix or vector of the element in the paper's array format."""

    def __init__(self, term: Term):
        self.term = term
        self.section_parameters = _section_parameters(term)
        self.eccentricities = energy.ECCENTRICITY if term.is_vector else ()
        self.parameters = (*self.eccentricities, *self.section_parameters)
        self.integrals = element_integrals(term, self.parameters)
        self.degree = integrand_degree(term)

    @property
    def name(self) -> str:
        return self.term.name

    @cached_property
    def monomials(self) -> tuple[sp.Expr, ...]:
        """The polynomial basis: 1, then the section coefficients (times each eccentricity)."""
        section = (sp.Integer(1), *self.section_parameters)
        if not self.eccentricities:
            return section
        return tuple(e * s for e in self.eccentricities for s in section)


    @cached_property
    def exact(self) -> sp.Matrix:
        """The exact matrix without its physical constant (SymPy)."""
        shape = (N_DOF, 1) if self.term.is_vector else (N_DOF, N_DOF)
        return to_matrix(self.integrals, self.parameters, shape, self.term.symmetry)

    @cached_property
    def _monomial_exponents(self) -> tuple[tuple[int, ...], ...]:
        return tuple(tuple(sp.degree(m, p) for p in self.parameters) for m in self.monomials)

    @cached_property
    def _raw(self) -> dict[tuple[int, int], tuple[int, tuple[Fraction, ...]]]:
        raw = {}
        for position, (k, coefficients) in self.integrals.items():
            assert set(coefficients) <= set(self._monomial_exponents), (self.name, position)
            raw[position] = (k, tuple(coefficients.get(e, Fraction(0))
                                      for e in self._monomial_exponents))
        return dict(sorted(raw.items(), key=lambda item: (item[0][1], item[0][0])))

    @cached_property
    def denominator(self) -> int:
        """(n + 1)!, the paper's convention; the coefficients must come out integers."""
        denominator = math.factorial(self.degree + 1)
        for _, coefficients in self._raw.values():
            for c in coefficients:
                assert (c * denominator).denominator == 1, (self.name, c)
        return denominator

    @cached_property
    def l_power(self) -> int:
        return min(k for k, _ in self._raw.values())

    @cached_property
    def entries(self) -> tuple[Entry, ...]:
        return tuple(
            Entry(r + 1, c + 1, k - self.l_power,
                  tuple(int(x * self.denominator) for x in coefficients))
            for (r, c), (k, coefficients) in self._raw.items()
        )

    @cached_property
    def groups(self) -> tuple[Group, ...]:
        buckets: dict[tuple, list[tuple[Member, Entry]]] = {}
        for entry in self.entries:
            first = next(c for c in entry.coefficients if c != 0)
            sign = 1 if first > 0 else -1
            key = (entry.l_power, tuple(sign * c for c in entry.coefficients))
            buckets.setdefault(key, []).append((Member(sign, entry.row, entry.col), entry))
        groups = []
        for items in buckets.values():
            head_sign = items[0][0].sign
            members = tuple(Member(m.sign * head_sign, m.row, m.col) for m, _ in items)
            groups.append(Group(members, items[0][1]))
        return tuple(groups)


def build_all() -> tuple[ElementMatrix, ...]:
    """Every matrix and vector of the element, in the order of ``energy.TERMS``."""
    return tuple(ElementMatrix(term) for term in energy.TERMS)
