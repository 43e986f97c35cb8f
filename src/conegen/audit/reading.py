"""The grammar of a reading: entry lines as members and a value, and expressions over fractions.

An entry line reads ``(5,1) = -(6,2) = M l (3 a1 + 2)``: signed members (matrix
positions, or ``{Qc1}`` vector entries) equal to each other and to a value (a sign,
M, a power of l, an optional eccentricity and an integer polynomial in the section
monomials). The other lines are expressions (``+ - * / ** n!`` over names), compared
with the derived ones at seeded random rational points.
"""

from __future__ import annotations

import ast
import math
import operator
import random
import re
from dataclasses import dataclass
from fractions import Fraction
from functools import cache

#: A member: ``(row,col)`` or ``{Qc<index>}`` / ``{Qs<index>}``, optionally signed ('?': illegible index).
MEMBER = re.compile(r"^(-?)\((\d+),(\d+)\)$|^(-?)\{Q([cs])(\d+|\?)\}$")
_TERM = re.compile(r"^(-?)M(?: l(\d*))?(?: ([a-z]_[a-z]))? \(([^()]*)\)$")


class ReadingError(ValueError):
    """A reading that cannot be parsed (e.g. an illegible index '?')."""


@dataclass(frozen=True)
class Member:
    sign: int
    matrix: str  # table name
    row: int
    col: int

    def text(self) -> str:
        sign = "-" if self.sign < 0 else ""
        if self.matrix in ("Qc", "Qs"):
            return f"{sign}{{{self.matrix}{self.row}}}"
        return f"{sign}({self.row},{self.col})"


@dataclass(frozen=True)
class Value:
    """sign * M * l^k * polynomial, coefficients by monomial name."""

    l_power: int
    coefficients: dict[str, int]


def _split_top(text: str) -> list[str]:
    """Split 'a + b - c' at top-level + and - (outside parentheses), keeping signs."""
    parts, depth, current = [], 0, ""
    for i, ch in enumerate(text):
        depth += ch == "("
        depth -= ch == ")"
        if depth == 0 and ch in "+-" and current.strip() and text[i - 1] == " ":
            parts.append(current.strip())
            current = ch if ch == "-" else ""
            continue
        current += ch
    parts.append(current.strip())
    return [p.replace("- ", "-", 1) if p.startswith("- ") else p for p in parts]


def _polynomial(text: str) -> dict[str, int]:
    out: dict[str, int] = {}
    for term in _split_top(text):
        pieces = term.replace("-", "- ", 1).split() if term.startswith("-") else term.split()
        sign = 1
        if pieces[0] == "-":
            sign, pieces = -1, pieces[1:]
        if not pieces[0].isdigit():
            raise ReadingError(f"bad coefficient in {text!r}")
        name = pieces[1] if len(pieces) > 1 else "1"
        out[name] = out.get(name, 0) + sign * int(pieces[0])
    return out


def _member(text: str, matrix: str) -> Member:
    match = MEMBER.match(text.strip())
    if not match:
        raise ReadingError(f"unreadable member {text!r}")
    if match.group(2):
        return Member(-1 if match.group(1) else 1, matrix, int(match.group(2)), int(match.group(3)))
    if match.group(6) == "?":
        raise ReadingError(f"illegible index in {text!r}")
    return Member(-1 if match.group(4) else 1, f"Q{match.group(5)}", int(match.group(6)), 1)


def _value(text: str) -> Value:
    l_power, coefficients = None, {}
    for term in _split_top(text):
        match = _TERM.match(term)
        if not match:
            raise ReadingError(f"unreadable value term {term!r}")
        sign = -1 if match.group(1) else 1
        power = 0 if match.group(2) is None and " l" not in term.split("(")[0] else int(match.group(2) or 1)
        if l_power is not None and power != l_power:
            raise ReadingError(f"mixed powers of l in {text!r}")
        l_power = power
        eccentricity = match.group(3)
        for name, c in _polynomial(match.group(4)).items():
            if eccentricity:
                name = eccentricity if name == "1" else f"{name}*{eccentricity}"
            coefficients[name] = coefficients.get(name, 0) + sign * c
    return Value(l_power or 0, coefficients)


@cache
def parse_entry_cached(reading: str, matrix: str) -> tuple[tuple[Member, ...], Value | None]:
    """``parse_entry`` as tuples, memoized (the layout scoring reads every line 3072 times)."""
    sides = [s.strip() for s in reading.split(" = ")]
    if sides[-1].lstrip("-").startswith("M"):
        return tuple(_member(s, matrix) for s in sides[:-1]), _value(sides[-1])
    return tuple(_member(s, matrix) for s in sides), None


def parse_entry(reading: str, matrix: str) -> tuple[list[Member], Value | None]:
    """'(5,1) = -(6,2) = M l (...)' -> members and value (None: the last member is the head)."""
    members, value = parse_entry_cached(reading, matrix)
    return list(members), value


# ---------------------------------------------------------------- expressions

_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow}


def evaluate(text: str, names: dict[str, Fraction]) -> Fraction:
    """Evaluate +, -, *, /, ** and n! over Fractions; unknown names raise ReadingError."""
    text = re.sub(r"(\d+)!", lambda m: str(math.factorial(int(m.group(1)))), text.replace("^", "**")).strip()
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError as error:
        raise ReadingError(f"unreadable expression {text!r}") from error

    def walk(node: ast.AST) -> Fraction:
        if isinstance(node, ast.Expression):
            return walk(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, int):
            return Fraction(node.value)
        if isinstance(node, ast.Name):
            if node.id not in names:
                raise ReadingError(f"unknown name {node.id!r}")
            return names[node.id]
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            return -walk(node.operand)
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            return _BINARY[type(node.op)](walk(node.left), walk(node.right))
        raise ReadingError(f"unsupported syntax in {text!r}")

    return walk(tree)


_PHYSICAL = ("mu", "A_i", "I_i", "l", "Omega", "E", "G", "k", "P", "pi", "xi",
             "r_i", "R_i", "rho", "sigma")


def sample_points(count: int = 5) -> list[dict[str, Fraction]]:
    """Seeded random rational values of the physical names (the same points on every call)."""
    rng = random.Random(1985)
    return [{v: Fraction(rng.randint(2, 97), rng.randint(2, 97)) for v in _PHYSICAL}
            for _ in range(count)]


def same_function(left: str, right: str) -> bool:
    """Equality of two expressions at seeded random rational points."""
    try:
        return all(evaluate(left, point) == evaluate(right, point) for point in sample_points())
    except (ReadingError, ZeroDivisionError):
        return False
