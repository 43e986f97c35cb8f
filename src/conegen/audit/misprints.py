"""Misprint arguments: an independent sum rule that holds for the derived value and fails for the printed.

``translational-mass-sum``: t^T MT t = mu int A ds for a rigid translation t.
``unbalance-force-sum``: the unbalance vector's two entries of a rigid translation add up to
Omega^2 mu int A (e or f) ds. A line's misprint verdict holds when its argument does and the
rest of the line matches once the misprinted member (or value) is set aside.
"""

from __future__ import annotations

import itertools
from fractions import Fraction

from ..element.coefficients import ElementTable, ExactEntry, load_tables
from .checks import as_vector, check_line, table_for
from .layouts import ADOPTED, derived_entry
from .reading import Member, ReadingError, parse_entry
from .results import MisprintArgument


def _rigid_translation_rows(row: int) -> tuple[int, int]:
    """The two rows of a rigid translation in the plane of ``row`` (v: 1, 5; w: 2, 6)."""
    return (1, 5) if row % 2 == 1 else (2, 6)


def _sum_rule_mass(member: Member, printed: ExactEntry, transform: str | None) -> tuple[bool, bool]:
    """t^T MT t = mu int A ds for a rigid translation t, with derived and printed values."""
    table = load_tables()["MT"]
    row, col = member.row, member.col
    if transform == "coriolis":  # the printed P(r, c) = 2 N MT stands for MT(partner, c)
        partner, factor = (row - 1, 2) if row % 2 == 0 else (row + 1, -2)
        row, printed = partner, (printed[0], tuple(Fraction(c, factor) for c in printed[1]))
    first, second = _rigid_translation_rows(row)
    exact_total = tuple(Fraction(table.denominator, k + 1) for k in range(len(table.monomials)))

    def total(replaced: ExactEntry | None) -> tuple[Fraction, ...]:
        sums = [Fraction(0)] * len(table.monomials)
        for r, c in itertools.product((first, second), repeat=2):
            entry = table.get(r, c)
            if replaced is not None and {r, c} == {row, col}:
                entry = replaced
            if entry is not None:
                assert entry[0] == 0
                sums = [s + x for s, x in zip(sums, entry[1])]
        return tuple(sums)

    return total(None) == exact_total, total(printed) == exact_total


def _sum_rule_force(member: Member, printed: ExactEntry, transform: str | None) -> tuple[bool, bool]:
    """Q_rows(first) + Q_rows(second) = Omega^2 mu int A (e or f) ds."""
    table = load_tables()[member.matrix]
    rows = _rigid_translation_rows(member.row)
    width = 3  # 1, a1, a2 per eccentricity
    # int_0^1 (1 - xi) xi^k = 1/(k+1) - 1/(k+2);  int_0^1 xi xi^k = 1/(k+2)
    left = [Fraction(1, k + 1) - Fraction(1, k + 2) for k in range(width)]
    right = [Fraction(1, k + 2) for k in range(width)]
    # Qc loads (e, f) on (v, w); Qs loads (-f, e).
    load = {("Qc", 1): ("e", 1), ("Qc", 2): ("f", 1), ("Qs", 1): ("f", -1), ("Qs", 2): ("e", 1)}
    letter, sign = load[(member.matrix, 2 - member.row % 2)]
    exact = []
    for monomial in table.monomials:
        ecc = monomial.split("*")[-1]
        k = 0 if "*" not in monomial else int(monomial[1])
        if ecc[0] != letter:
            exact.append(Fraction(0))
        else:
            moments = left if ecc.endswith("_i") else right
            exact.append(sign * moments[k] * table.denominator)

    def total(replaced: ExactEntry | None) -> tuple[Fraction, ...]:
        sums = [Fraction(0)] * len(table.monomials)
        for r in rows:
            entry = replaced if (replaced is not None and r == member.row) else table.get(r)
            if entry is not None:
                sums = [s + x for s, x in zip(sums, entry[1])]
        return tuple(sums)

    return total(None) == tuple(exact), total(printed) == tuple(exact)


ARGUMENTS = {"translational-mass-sum": _sum_rule_mass, "unbalance-force-sum": _sum_rule_force}


def _entry_text(table: ElementTable, entry: ExactEntry | None) -> str:
    if entry is None:
        return "0"
    terms = [f"{c} {m}" if m != "1" else str(c) for c, m in zip(entry[1], table.monomials) if c]
    return f"M l^{entry[0]} (" + " + ".join(terms).replace("+ -", "- ") + ")"


def misprint_argument(line: dict, reading: str, transform: str | None) -> MisprintArgument | None:
    """The sum-rule argument for the line's misprinted member (None: the reading lacks it)."""
    spec = line["misprint"]
    try:
        members, value = parse_entry(reading, line["matrix"])
    except ReadingError:
        return None
    member = next((m for m in members if m.text().lstrip("-") == spec["member"]), None)
    if member is None or value is None:
        return None
    table = table_for(member, line["matrix"])
    printed = as_vector(value, table)
    printed = (printed[0], tuple(member.sign * c for c in printed[1]))
    derived_ok, printed_ok = ARGUMENTS[spec["argument"]](member, printed, transform)
    derived = derived_entry(table, member.row, member.col, ADOPTED, transform)
    return MisprintArgument(member=spec["member"], argument=spec["argument"], derived_satisfies=derived_ok,
                            printed_satisfies=printed_ok, derived=_entry_text(table, derived),
                            printed=_entry_text(table, printed), note=spec["note"])


def _without_member(reading: str, member: str, scope: str) -> str | None:
    """What is left to check of an entry line once its misprint is set aside.

    scope "member": the line without that member; scope "value": the members
    alone, the misprinted one last (the head of the relations). None when
    nothing is left to check.
    """
    sides = [s.strip() for s in reading.split(" = ")]
    if scope == "value":
        members = [s for s in sides[:-1] if s.lstrip("-") != member]
        head = next(s for s in sides[:-1] if s.lstrip("-") == member)
        return " = ".join([*members, head]) if members else None
    kept = [s for s in sides if s.lstrip("-") != member]
    if len(kept) < 2 or kept[0].lstrip("-").startswith("M"):
        return None
    return " = ".join(kept)


def misprint_holds(line: dict, reading: str, transform: str | None) -> tuple[MisprintArgument | None, bool]:
    """The misprint argument on a reading, and whether the misprint verdict holds.

    The rest of the line must match once the misprint is set aside: the other
    members against the value (a misprinted member), or against the misprinted
    member as head (a misprinted value shared by every member).
    """
    argument = misprint_argument(line, reading, transform)
    if argument is None:
        return None, False
    others = _without_member(reading, line["misprint"]["member"], line["misprint"].get("scope", "member"))
    rest_ok = others is None or check_line(line, others, ADOPTED, transform)
    return argument, argument.holds and rest_ok
