"""Audit of the printed appendix against the derivation.

Every printed line of the seed's appendix is transcribed in
``data/printed_appendix.toml`` (verbatim OCR, a reading with glyphs only, and
named corrections). Each line is held against the generated coefficient tables
in exact integer arithmetic and classified:

``exact``          the reading (the OCR text with glyph readings only) matches;
``ocr-corrected``  it matches once its named corrections are applied, and each
                   correction is necessary (leaving any one out fails); a letter
                   read as an index digit is such a correction ("index glyph");
``illegible``      part of the line's value is lost or illegible and the reading
                   takes it from the derivation (the line's ``illegible`` reason
                   says what and where from): the legible rest matches, the
                   filled-in part is not evidence;
``systematic``     it matches only through the listing's documented transformation
                   (the translational-mass listing is 2 [N][MT]);
``misprint``       no reading matches, and an independent sum rule holds for the
                   derived value and fails for the printed one;
``mismatch``       anything else.

Lines are counted by status and by group (matrix entries, prefactors, shape
functions, definitions). The DOF layout is scored too: every signed permutation
of the six DOF kinds (orders of v, w, B, Gamma within an end, of the two shear
coordinates, and a sign for each kind; 3072 layouts) is applied to the derived
matrices and the printed members that match as read (index glyphs read as
digits, no other correction) are counted. A prefactor line with an alternative
reading has its matrix's lines scored under each reading.
"""

from __future__ import annotations

import ast
import itertools
import math
import operator
import random
import re
import tomllib
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cache
from importlib import resources

from .element.coefficients import ElementTable, ExactEntry, load_tables, raw_tables

N_DOF = 12
STATUSES = ("exact", "ocr-corrected", "illegible", "systematic", "misprint", "mismatch")
#: Group of each line kind, in the order the summary counts them.
GROUPS = {"entry": "entries", "prefactor": "prefactors", "shape-function": "shape functions",
          "shape-row": "shape functions", "section": "definitions", "quarter-turn": "definitions",
          "statement": "definitions"}
#: The factor of the Coriolis listing transform P = 2 N M.
CORIOLIS_FACTOR = 2

# ---------------------------------------------------------------- transcription


def load_transcription() -> dict:
    """The transcription of the printed appendix (data/printed_appendix.toml)."""
    data = resources.files("conegen").joinpath("data/printed_appendix.toml").read_bytes()
    return tomllib.loads(data.decode("utf-8"))


# ---------------------------------------------------------------- layouts

#: DOF kinds and their (left, right) positions in the derived layout.
KINDS = {"v": (1, 5), "w": (2, 6), "B": (3, 7), "Gamma": (4, 8), "beta": (9, 11), "gamma": (10, 12)}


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


def _scaled(entry: ExactEntry | None, factor: int) -> ExactEntry | None:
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
        return _scaled(derived_entry(table, partner, col, layout), factor)
    if transform is not None:
        raise ValueError(f"unknown transform {transform!r}")
    if table.is_vector:
        return _scaled(table.get(layout.perm[row - 1]), layout.signs[row - 1])
    sign = layout.signs[row - 1] * layout.signs[col - 1]
    return _scaled(table.get(layout.perm[row - 1], layout.perm[col - 1]), sign)


# ---------------------------------------------------------------- reading grammar

_MEMBER = re.compile(r"^(-?)\((\d+),(\d+)\)$|^(-?)\{Q([cs])(\d+|\?)\}$")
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
    match = _MEMBER.match(text.strip())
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
def _parse_entry(reading: str, matrix: str) -> tuple[tuple[Member, ...], Value | None]:
    sides = [s.strip() for s in reading.split(" = ")]
    if sides[-1].lstrip("-").startswith("M"):
        return tuple(_member(s, matrix) for s in sides[:-1]), _value(sides[-1])
    return tuple(_member(s, matrix) for s in sides), None


def parse_entry(reading: str, matrix: str) -> tuple[list[Member], Value | None]:
    """'(5,1) = -(6,2) = M l (...)' -> members and value (None: the last member is the head)."""
    members, value = _parse_entry(reading, matrix)
    return list(members), value


# ---------------------------------------------------------------- matching


def _as_vector(value: Value, table: ElementTable) -> tuple[int, tuple[int, ...]] | None:
    if set(value.coefficients) - set(table.monomials):
        return None
    return value.l_power, tuple(value.coefficients.get(m, 0) for m in table.monomials)


@cache
def _value_targets(reading: str, matrix: str,
                   scale: Fraction) -> tuple[tuple[Member, tuple[int, tuple[Fraction, ...]] | None], ...]:
    """Each member of a line with a value, and that value times ``scale`` over its table."""
    members, value = _parse_entry(reading, matrix)
    targets = []
    for member in members:
        vector = _as_vector(value, _table_for(member, matrix))
        targets.append((member, vector and (vector[0], tuple(scale * c for c in vector[1]))))
    return tuple(targets)


def _table_for(member: Member, listing_matrix: str) -> ElementTable:
    tables = load_tables()
    return tables[member.matrix if member.matrix in tables else listing_matrix]


@dataclass
class LineCheck:
    ok: bool
    matched: int
    total: int
    failed: list[str] = field(default_factory=list)


def check_entry(reading: str, matrix: str, layout: Layout, transform: str | None,
                scale: Fraction = Fraction(1)) -> LineCheck:
    """Hold one entry line against the derived tables under a layout and transform.

    ``scale`` is the ratio of the prefactor the value is read with to the derived one.
    """
    try:
        members, value = parse_entry(reading, matrix)
    except ReadingError as error:
        return LineCheck(False, 0, 1, [str(error)])

    def signed(member: Member) -> ExactEntry | None:
        table = _table_for(member, matrix)
        return _scaled(derived_entry(table, member.row, member.col, layout, transform), member.sign)

    if value is not None:
        targets = list(_value_targets(reading, matrix, scale))
    else:
        head = members[-1]
        head_value = signed(head)
        members = members[:-1]
        if head_value is None:
            return LineCheck(False, 0, len(members), [f"{head.text()} is zero"])
        targets = [(m, head_value) for m in members]
    failed = [m.text() for m, target in targets if target is None or signed(m) != target]
    return LineCheck(not failed, len(targets) - len(failed), len(targets), failed)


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


def _samples(variables: tuple[str, ...], count: int = 5) -> list[dict[str, Fraction]]:
    rng = random.Random(1985)
    return [{v: Fraction(rng.randint(2, 97), rng.randint(2, 97)) for v in variables}
            for _ in range(count)]


_PHYSICAL = ("mu", "A_i", "I_i", "l", "Omega", "E", "G", "k", "P", "pi", "xi",
             "r_i", "R_i", "rho", "sigma")


def same_function(left: str, right: str) -> bool:
    """Equality of two expressions at seeded random rational points."""
    try:
        return all(evaluate(left, point) == evaluate(right, point)
                   for point in _samples(_PHYSICAL))
    except (ReadingError, ZeroDivisionError):
        return False


# ---------------------------------------------------------------- checks by kind


def _check_function(reading: str) -> bool:
    name, _, expr = (s.strip() for s in reading.partition("="))
    derived = raw_tables()["shape_functions"].get(name)
    return derived is not None and same_function(expr, derived["expr"])


def _check_section(reading: str) -> bool:
    name, _, expr = (s.strip() for s in reading.partition("="))
    derived = raw_tables()["section_coefficients"].get(name)
    return derived is not None and same_function(expr, derived["expr"])


def _check_row(reading: str, line: dict) -> bool:
    derived = raw_tables()["shape_matrices"][line["matrix"]][line["row"] - 1]
    return reading.split() == derived


def _derived_prefactor(table: ElementTable) -> str:
    return f"{table.constant}*l**({table.l_power})/{table.denominator}"


def _check_prefactor(reading: str, line: dict) -> bool:
    return same_function(reading.partition("=")[2], _derived_prefactor(load_tables()[line["matrix"]]))


def prefactor_ratio(reading: str, matrix: str) -> Fraction | None:
    """Read prefactor over the derived one, if constant at the sample points (else None)."""
    derived = _derived_prefactor(load_tables()[matrix])
    try:
        ratios = {evaluate(reading.partition("=")[2], point) / evaluate(derived, point)
                  for point in _samples(_PHYSICAL)}
    except (ReadingError, ZeroDivisionError):
        return None
    return ratios.pop() if len(ratios) == 1 else None


def _check_quarter_turn(reading: str) -> bool:
    try:
        return ast.literal_eval(reading) == raw_tables()["quarter_turn"]
    except (ValueError, SyntaxError):
        return False


def _commutes_with_quarter_turn(table: ElementTable) -> bool:
    """M N == N M exactly, N the 12 x 12 block form of [N] (q = R p covariance)."""
    def n_times(rows_first: bool, r: int, c: int) -> ExactEntry | None:
        if rows_first:  # (N M)(r, c)
            partner, factor = (r - 1, 1) if r % 2 == 0 else (r + 1, -1)
            return _scaled(table.get(partner, c), factor)
        partner, factor = (c + 1, 1) if c % 2 == 1 else (c - 1, -1)  # (M N)(r, c)
        return _scaled(table.get(r, partner), factor)
    return all(n_times(True, r, c) == n_times(False, r, c)
               for r in range(1, N_DOF + 1) for c in range(1, N_DOF + 1))


def _check_statement(line: dict) -> bool:
    tables = load_tables()
    if line["check"] == "rotation-blocks":
        return all(_commutes_with_quarter_turn(t) for t in tables.values() if not t.is_vector)
    if line["check"] == "symmetric":
        return tables[line["matrix"]].symmetry == "symmetric"
    raise ValueError(f"unknown statement check {line['check']!r}")


def check_line(line: dict, reading: str, layout: Layout = ADOPTED,
               transform: str | None = None) -> bool:
    kind = line["kind"]
    if kind == "entry":
        return check_entry(reading, line["matrix"], layout, transform).ok
    if kind == "shape-function":
        return _check_function(reading)
    if kind == "shape-row":
        return _check_row(reading, line)
    if kind == "section":
        return _check_section(reading)
    if kind == "prefactor":
        return _check_prefactor(reading, line)
    if kind == "quarter-turn":
        return _check_quarter_turn(reading)
    if kind == "statement":
        return _check_statement(line)
    raise ValueError(f"unknown line kind {kind!r}")


# ---------------------------------------------------------------- misprint arguments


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


def _misprint_argument(line: dict, reading: str, transform: str | None) -> dict | None:
    """The sum-rule argument for the line's misprinted member (None: the reading lacks it)."""
    spec = line["misprint"]
    try:
        members, value = parse_entry(reading, line["matrix"])
    except ReadingError:
        return None
    member = next((m for m in members if m.text().lstrip("-") == spec["member"]), None)
    if member is None or value is None:
        return None
    table = _table_for(member, line["matrix"])
    printed = _as_vector(value, table)
    printed = (printed[0], tuple(member.sign * c for c in printed[1]))
    derived_ok, printed_ok = ARGUMENTS[spec["argument"]](member, printed, transform)
    derived = derived_entry(table, member.row, member.col, ADOPTED, transform)
    return {
        "kind": "misprint",
        "member": spec["member"],
        "argument": spec["argument"],
        "derived_satisfies": derived_ok,
        "printed_satisfies": printed_ok,
        "derived": _entry_text(table, derived),
        "printed": _entry_text(table, printed),
        "note": spec["note"],
    }


def _entry_text(table: ElementTable, entry: ExactEntry | None) -> str:
    if entry is None:
        return "0"
    terms = [f"{c} {m}" if m != "1" else str(c) for c, m in zip(entry[1], table.monomials) if c]
    return f"M l^{entry[0]} (" + " + ".join(terms).replace("+ -", "- ") + ")"


# ---------------------------------------------------------------- the audit


def _apply(reading: str, corrections: list[dict]) -> str:
    for correction in corrections:
        if correction["from"] not in reading:
            raise ValueError(f"correction {correction['from']!r} not found in {reading!r}")
        reading = reading.replace(correction["from"], correction["to"], 1)
    return reading


def layout_reading(line: dict) -> str:
    """The reading with its index glyphs read as digits and no other correction."""
    return _apply(line["reading"], [c for c in line.get("corrections", []) if c["kind"] == "index glyph"])


def _misprint_holds(line: dict, reading: str, transform: str | None) -> tuple[dict | None, bool]:
    """The misprint argument on a reading, and whether the misprint verdict holds.

    The rest of the line must match once the misprint is set aside: the other
    members against the value (a misprinted member), or against the misprinted
    member as head (a misprinted value shared by every member).
    """
    argument = _misprint_argument(line, reading, transform)
    if argument is None:
        return None, False
    others = _without_member(reading, line["misprint"]["member"], line["misprint"].get("scope", "member"))
    rest_ok = others is None or check_line(line, others, ADOPTED, transform)
    return argument, argument["derived_satisfies"] and not argument["printed_satisfies"] and rest_ok


def audit_line(line: dict, transforms: dict[str, str]) -> dict:
    """Classify one transcribed line (see the module docstring) with its reasons."""
    transform = transforms.get(line["matrix"]) if line["kind"] == "entry" else None
    reading = line["reading"]
    corrections = line.get("corrections", [])
    illegible = "illegible" in line
    result = {"id": line["id"], "printed": line["printed"], "matrix": line.get("matrix", line["kind"]),
              "kind": line["kind"], "group": GROUPS[line["kind"]], "reading": reading,
              "corrections": []}
    for key in ("note", "illegible"):
        if key in line:
            result[key] = line[key]

    def ok(text: str, with_transform: bool = transform is not None) -> bool:
        return check_line(line, text, ADOPTED, transform if with_transform else None)

    def without(i: int) -> str:
        return _apply(reading, corrections[:i] + corrections[i + 1:])

    corrected = _apply(reading, corrections)
    result["corrected_reading"] = corrected
    systematic = []
    if transform is not None:
        systematic = [{"kind": "systematic", "transform": transform,
                       "note": "the listing is 2 [N][MT]: see the listing note"}]
    if not illegible and ok(reading, False):
        result["status"] = "exact"
        return result
    if not illegible and transform is not None and ok(reading, True):
        result.update(status="systematic", corrections=systematic)
        return result
    if (corrections or illegible) and ok(corrected):
        necessary = [not ok(without(i)) for i in range(len(corrections))]
        result["corrections"] = systematic + [dict(c, necessary=n) for c, n in zip(corrections, necessary)]
        if all(necessary):
            result["status"] = "illegible" if illegible else "ocr-corrected"
            return result
        result["problem"] = "a listed correction is not necessary"
    elif "misprint" in line:
        argument, holds = _misprint_holds(line, corrected, transform)
        necessary = [not _misprint_holds(line, without(i), transform)[1] for i in range(len(corrections))]
        result["corrections"] = (systematic + [dict(c, necessary=n) for c, n in zip(corrections, necessary)]
                                 + ([argument] if argument else []))
        if holds and all(necessary):
            result["status"] = "misprint"
            return result
        result["problem"] = ("a listed correction is not necessary" if holds
                             else "the misprint argument does not hold")
    result["status"] = "mismatch"
    if "problem" not in result:
        check = check_entry(corrected, line["matrix"], ADOPTED, transform) if line["kind"] == "entry" else None
        result["problem"] = (f"members not matching: {', '.join(check.failed)}" if check
                             else "the reading does not match the derivation")
    return result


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


def _matched(lines: list[dict], layout: Layout, transform: str | None,
             scale: Fraction = Fraction(1)) -> tuple[int, int]:
    """Members matched and members in all, of entry lines as read (``layout_reading``)."""
    checks = [check_entry(layout_reading(line), line["matrix"], layout, transform, scale) for line in lines]
    return sum(c.matched for c in checks), sum(c.total for c in checks)


def score_layouts(lines: list[dict], transforms: dict[str, str]) -> list[dict]:
    """Printed members matched as read (index glyphs only) under every candidate layout."""
    entries = [line for line in lines if line["kind"] == "entry"]
    scores = []
    for layout in candidate_layouts():
        matched = total = transformed_matched = 0
        for line in entries:
            check = check_entry(layout_reading(line), line["matrix"], layout, transforms.get(line["matrix"]))
            matched += check.matched
            total += check.total
            transformed_matched += check.matched if line["matrix"] in transforms else 0
        scores.append({"layout": layout.name, "adopted": layout.is_identity, "matched": matched,
                       "members": total, "MT_matched": transformed_matched})
    return scores


def prefactor_readings(lines: list[dict], transforms: dict[str, str]) -> list[dict]:
    """A listing's scores under each reading of its illegible prefactor line.

    For every prefactor line with an ``alternative`` whose matrix has a listing
    transform: per reading, the ratio of the read prefactor to the derived one,
    the best plain reading of the listing over all layouts, and the listing read
    as N M and as 2 N M under the adopted layout.
    """
    out = []
    for line in lines:
        if line["kind"] != "prefactor" or "alternative" not in line or line["matrix"] not in transforms:
            continue
        matrix = line["matrix"]
        listing = [e for e in lines if e["kind"] == "entry" and e["matrix"] == matrix]
        readings = [{"reading": line["reading"], "note": line["illegible"], "adopted": True},
                    {**line["alternative"], "adopted": False}]
        for reading in readings:
            ratio = prefactor_ratio(reading["reading"], matrix)
            if ratio is None:
                raise ValueError(f"{line['id']}: {reading['reading']!r} is no multiple of the "
                                 "derived prefactor")
            plain = {layout.name: _matched(listing, layout, None, ratio)[0]
                     for layout in candidate_layouts()}
            best = max(plain.values())
            reading.update(
                ratio=str(ratio),
                members=_matched(listing, ADOPTED, None, ratio)[1],
                plain_best=best,
                plain_best_layout=min(name for name, score in plain.items() if score == best),
                plain_tied=sum(score == best for score in plain.values()),
                N_M=_matched(listing, ADOPTED, transforms[matrix], CORIOLIS_FACTOR * ratio)[0],
                two_N_M=_matched(listing, ADOPTED, transforms[matrix], ratio)[0],
            )
        out.append({"line": line["id"], "matrix": matrix, "readings": readings})
    return out


def _shown_members(line: dict) -> list[Member]:
    try:
        members, _ = parse_entry(_apply(line["reading"], line.get("corrections", [])), line["matrix"])
    except ReadingError:
        return []
    return members


def _misprinted_members(line: dict) -> set[tuple[str, int, int]]:
    """Members a misprint line shows only with a misprinted value."""
    spec = line.get("misprint")
    if spec is None:
        return set()
    return {(m.matrix, m.row, m.col) for m in _shown_members(line)
            if spec.get("scope", "member") == "value" or m.text().lstrip("-") == spec["member"]}


def unprinted(lines: list[dict], transforms: dict[str, str]) -> dict[str, dict]:
    """Per matrix: the derived nonzero entries (stored triangle) no printed member shows,
    and those shown only with a misprinted value."""
    tables = load_tables()
    shown: set[tuple[str, int, int]] = set()
    misprinted: set[tuple[str, int, int]] = set()
    for line in lines:
        if line["kind"] != "entry":
            continue
        bad = _misprinted_members(line)
        misprinted |= bad
        shown |= {(m.matrix, m.row, m.col) for m in _shown_members(line)} - bad
    out = {}
    for name, table in tables.items():
        transform = transforms.get(name)
        positions = ([(r, 1) for r in range(1, N_DOF + 1)] if table.is_vector else
                     [(r, c) for c in range(1, N_DOF + 1) for r in range(c, N_DOF + 1)])
        nonzero = [(r, c) for r, c in positions
                   if derived_entry(table, r, c, ADOPTED, transform) is not None]
        text = {(r, c): f"{{{name}{r}}}" if table.is_vector else f"({r},{c})" for r, c in nonzero}
        out[name] = {"listing": f"2 [N][{name}]" if transform else name, "nonzero": len(nonzero),
                     "not_shown": [text[rc] for rc in nonzero if (name, *rc) not in shown | misprinted],
                     "misprinted": [text[rc] for rc in nonzero if (name, *rc) in misprinted - shown]}
    return out


def _count(entries: list[dict]) -> dict[str, int]:
    return {status.replace("-", "_"): sum(e["status"] == status for e in entries) for status in STATUSES}


def _corrections_listed(entries: list[dict]) -> dict:
    """Textual corrections by the status of their line, and the index glyphs among them."""
    listed = [(e["status"], c) for e in entries for c in e["corrections"] if "from" in c]
    return {"total": len(listed),
            "by_status": {s.replace("-", "_"): sum(status == s for status, _ in listed) for s in STATUSES},
            "index_glyph": sum(c["kind"] == "index glyph" for _, c in listed),
            "all_necessary": all(c["necessary"] for _, c in listed)}


def run_audit(with_layouts: bool = True) -> dict:
    """The whole audit: every line, summaries, unprinted entries and (optionally) layouts."""
    data = load_transcription()
    transforms = {listing["matrix"]: listing["transform"] for listing in data.get("listing", [])}
    audited = [line for line in data["line"] if line["kind"] != "context"]
    entries = [audit_line(line, transforms) for line in audited]
    report = {
        "entries": entries,
        "summary": _count(entries),
        "summary_by_group": {group: _count([e for e in entries if e["group"] == group])
                             for group in dict.fromkeys(GROUPS.values())},
        "corrections": _corrections_listed(entries),
        "misprints": [dict(c, line=e["id"], listing=e["matrix"]) for e in entries
                      for c in e["corrections"] if c["kind"] == "misprint"],
        "listings": data.get("listing", []),
        "not_audited": [{"id": line["id"], "printed": line["printed"], "note": line["note"]}
                        for line in data["line"] if line["kind"] == "context"],
        "unprinted": unprinted(audited, transforms),
    }
    if with_layouts:
        scores = score_layouts(audited, transforms)
        ranked = sorted(scores, key=lambda s: (-s["matched"], not s["adopted"], s["layout"]))
        adopted = next(s for s in scores if s["adopted"])
        report["layouts"] = {
            "candidates": len(scores),
            "adopted": adopted,
            "best": ranked[:8],
            "tied_with_adopted": sum(s["matched"] == adopted["matched"] for s in scores),
            "prefactor_readings": prefactor_readings(audited, transforms),
        }
    return report
