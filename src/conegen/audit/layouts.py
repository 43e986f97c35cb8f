"""DOF layouts: the signed permutations of the six DOF kinds under which a printed entry is read.

Printed DOF k is ``signs[k-1]`` times derived DOF ``perm[k-1]``: orders of v, w, B,
Gamma within an end, of the two shear coordinates, and a sign for each kind (3072
layouts, the identity, which is adopted, first). ``derived_entry`` is the derived
entry at a printed position under a layout and a listing transform (the
translational-mass listing is P = 2 [N][MT]).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from ..element.coefficients import ElementTable, ExactEntry

N_DOF = 12
#: DOF kinds and their (left, right) positions in the derived layout.
KINDS = {"v": (1, 5), "w": (2, 6), "B": (3, 7), "Gamma": (4, 8), "beta": (9, 11), "gamma": (10, 12)}
#: The factor of the Coriolis listing transform P = 2 N M.
CORIOLIS_FACTOR = 2


@dataclass(frozen=True)
class Layout:
    """Printed DOF k is ``signs[k-1]`` times derived DOF ``perm[k-1]``."""

    name: str
    perm: tuple[int, ...]
    signs: tuple[int, ...]

    @property
    def is_identity(self) -> bool:
        return self.perm == tuple(range(1, N_DOF + 1)) and all(s == 1 for s in self.signs)


def candidate_layouts() -> list[Layout]:
    """The 3072 signed permutations of DOF kinds (the identity first)."""
    primary = ("v", "w", "B", "Gamma")
    layouts = []
    for order in itertools.permutations(primary):
        for shear in (("beta", "gamma"), ("gamma", "beta")):
            for flips in itertools.product((1, -1), repeat=6):
                kinds = (*order, *shear)
                sign_of = dict(zip(("v", "w", "B", "Gamma", "beta", "gamma"), flips))
                perm, signs = [0] * N_DOF, [0] * N_DOF
                slots = ((1, 5), (2, 6), (3, 7), (4, 8), (9, 11), (10, 12))
                for slot, kind in zip(slots, kinds):
                    for printed, derived in zip(slot, KINDS[kind]):
                        perm[printed - 1] = derived
                        signs[printed - 1] = sign_of[kind]
                name = (" ".join(f"{'-' if sign_of[k] < 0 else ''}{k}" for k in kinds))
                layouts.append(Layout(name, tuple(perm), tuple(signs)))
    layouts.sort(key=lambda lay: not lay.is_identity)
    return layouts


ADOPTED = candidate_layouts()[0]


def scaled(entry: ExactEntry | None, factor: int) -> ExactEntry | None:
    """An exact entry times an integer factor (None: zero)."""
    if entry is None or factor == 0:
        return None
    return entry[0], tuple(factor * c for c in entry[1])


def derived_entry(table: ElementTable, row: int, col: int, layout: Layout,
                  transform: str | None = None) -> ExactEntry | None:
    """The derived entry at printed (row, col) under a layout and a listing transform."""
    if transform == "coriolis":
        # P = 2 N M: row 2k of P is 2 M(2k-1, :); row 2k-1 is -2 M(2k, :).
        partner, factor = ((row - 1, CORIOLIS_FACTOR) if row % 2 == 0
                           else (row + 1, -CORIOLIS_FACTOR))
        return scaled(derived_entry(table, partner, col, layout), factor)
    if transform is not None:
        raise ValueError(f"unknown transform {transform!r}")
    if table.is_vector:
        return scaled(table.get(layout.perm[row - 1]), layout.signs[row - 1])
    sign = layout.signs[row - 1] * layout.signs[col - 1]
    return scaled(table.get(layout.perm[row - 1], layout.perm[col - 1]), sign)
