"""Code generation stage: kernel expressions for the NumPy and C99 backends.

The kernels never divide by the end area: every matrix entry is
(constant / D) l^(p+k) sum_m c_m S_m with the *section moments*
S_m = A_i a_m (a_0 = 1) or I_i d_m, the coefficients of A(xi) and I(xi)
themselves. They are polynomials in the radii, written here through the wall
thickness t = R_i - r_i and its change u = (R_j - R_i) - (r_j - r_i), so that

    A(xi) = pi (t + u xi) ((R_i + r_i) + (dR + dr) xi)
    I(xi) = pi/4 (t + u xi) ((R_i + r_i) + (dR + dr) xi) (R(xi)^2 + r(xi)^2)

are products of factors without cancellation: solid sections (r = 0), an end of
zero area and taper ratios near 1 (dR, dr -> 0) are all well defined, and a
thin wall keeps its relative accuracy. The entries of each matrix are
evaluated once per group of entries equal up to sign (the array format), after
SymPy's common-subexpression elimination; printing is SymPy's NumPy and C99
printers.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.numpy import NumPyPrinter

from .energy import CONSTANT_INPUTS
from .representation import ElementMatrix

# Kernel inputs, in the order of every kernel signature.
ri, Ri, rj, Rj, length = sp.symbols("ri Ri rj Rj length", real=True)
E, G_shear, rho, kappa, P = sp.symbols("E G rho kappa P", real=True)
e_i, e_j, f_i, f_j = sp.symbols("e_i e_j f_i f_j", real=True)
GEOMETRY = (ri, Ri, rj, Rj, length)
#: Every kernel input by name (the names of ``energy.Term.kernel_inputs``).
INPUT_SYMBOLS = {s.name: s for s in (*GEOMETRY, E, G_shear, kappa, rho, P, e_i, e_j, f_i, f_j)}

AREA = sp.symbols("A0:3", real=True)
INERTIA = sp.symbols("J0:5", real=True)


def section_moments() -> list[tuple[sp.Symbol, sp.Expr]]:
    """S_m of A(xi) = sum A_m xi^m and I(xi) = sum J_m xi^m, as products of factors.

    A = pi p(xi) with p = (t + u xi)(s0 + s1 xi), I = pi/4 p(xi) q(xi) with
    q = R^2 + r^2; the kernels evaluate these convolutions term by term. The
    thickness change u is dR - dr or tj - t, whichever has the smaller inputs
    (rounding error eps (|dR| + |dr|) against eps (t + tj)): near-cylinders and
    thin walls both keep their relative accuracy.
    """
    dR, dr, t, tj, u = sp.symbols("dR dr t tj u", real=True)
    s0, s1 = sp.symbols("s0 s1", real=True)
    p = sp.symbols("p0:3", real=True)
    q = sp.symbols("q0:3", real=True)
    definitions = [
        (dR, Rj - Ri), (dr, rj - ri), (t, Ri - ri), (tj, Rj - rj),
        # the wall-thickness change by whichever difference cancels less
        (u, sp.Piecewise((dR - dr, sp.Abs(dR) + sp.Abs(dr) <= t + tj), (tj - t, True))),
        (s0, Ri + ri), (s1, dR + dr),
        (p[0], t * s0), (p[1], t * s1 + u * s0), (p[2], u * s1),
        (q[0], Ri * Ri + ri * ri), (q[1], 2 * (Ri * dR + ri * dr)), (q[2], dR * dR + dr * dr),
    ]
    moments = [(AREA[m], sp.pi * p[m]) for m in range(3)]
    for m in range(5):
        terms = [p[a] * q[m - a] for a in range(3) if 0 <= m - a <= 2]
        moments.append((INERTIA[m], sp.pi / 4 * sp.Add(*terms)))
    return definitions + moments


def check_section_moments() -> None:
    """The moments reproduce pi(R^2 - r^2) and pi(R^4 - r^4)/4 at every xi."""
    xi = sp.Symbol("xi")
    values: dict[sp.Symbol, sp.Expr] = {}
    for symbol, expr in section_moments():
        if isinstance(expr, sp.Piecewise):  # both branches must be the same quantity
            branches = [sp.expand(e.subs(values)) for e, _ in expr.args]
            assert all(sp.expand(b - branches[0]) == 0 for b in branches)
            expr = branches[0]
        values[symbol] = sp.expand(expr.subs(values))
    R = Ri + (Rj - Ri) * xi
    r = ri + (rj - ri) * xi
    area = sum(values[AREA[m]] * xi**m for m in range(3))
    inertia = sum(values[INERTIA[m]] * xi**m for m in range(5))
    assert sp.expand(area - sp.pi * (R**2 - r**2)) == 0
    assert sp.expand(inertia - sp.pi * (R**4 - r**4) / 4) == 0



@dataclass(frozen=True)
class Kernel:
    name: str  # artifact name, e.g. "MT"
    function: str  # e.g. "translational_mass" (energy.Term.function)
    title: str
    inputs: tuple[sp.Symbol, ...]
    temporaries: list[tuple[sp.Symbol, sp.Expr]]
    groups: list[sp.Expr]  # one value per group, after CSE
    # (row, col, group index, sign), 0-based, every nonzero position of the full array
    positions: list[tuple[int, int, int, int]]
    is_vector: bool


def _group_value(matrix: ElementMatrix, coefficients, l_power: int) -> sp.Expr:
    term = matrix.term
    constant = sp.Mul(*(INPUT_SYMBOLS[name] for name in CONSTANT_INPUTS[term.factor]))
    section = ((sp.Integer(1),) if not matrix.section_parameters else
               (AREA if len(matrix.section_parameters) == 2 else INERTIA))
    if matrix.eccentricities:
        basis = [INPUT_SYMBOLS[str(e)] * s for e in matrix.eccentricities for s in section]
    else:
        basis = list(section)
    polynomial = sp.Add(*[int(c) * b for c, b in zip(coefficients, basis)])
    scale = sp.Rational(1, matrix.denominator) * constant * length ** (matrix.l_power + l_power)
    return scale * polynomial


def _inputs(matrix: ElementMatrix, expressions: list[sp.Expr]) -> tuple[sp.Symbol, ...]:
    """The term's declared kernel inputs, checked against the symbols the values use."""
    declared = tuple(INPUT_SYMBOLS[name] for name in matrix.term.kernel_inputs)
    used = set().union(*(e.free_symbols for e in expressions))
    if used & set(AREA + INERTIA):
        used = (used - set(AREA + INERTIA)) | set(GEOMETRY)
    assert used == set(declared), (matrix.name, sorted(map(str, used)), declared)
    return declared


def kernel(matrix: ElementMatrix) -> Kernel:
    """The kernel of one matrix: its group values after CSE, and where each goes."""
    values = [_group_value(matrix, g.entry.coefficients, g.entry.l_power) for g in matrix.groups]
    temporaries, reduced = sp.cse(values, symbols=sp.numbered_symbols("x"), order="canonical")
    positions = []
    symmetric = {"symmetric": 1, "skew": -1}.get(matrix.term.symmetry)
    for index, group in enumerate(matrix.groups):
        for member in group.members:
            r, c = member.row - 1, member.col - 1
            positions.append((r, c, index, member.sign))
            if symmetric is not None and r != c:
                positions.append((c, r, index, member.sign * symmetric))
    positions.sort()
    return Kernel(matrix.name, matrix.term.function, matrix.term.title,
                  _inputs(matrix, values), temporaries, reduced, positions,
                  matrix.term.is_vector)


def kernels(ir: tuple[ElementMatrix, ...]) -> list[Kernel]:
    return [kernel(m) for m in ir]


class _NumPy(NumPyPrinter):
    def _print_Pow(self, expr, rational=False):
        # small integer powers as products: exact and faster than numpy.power
        base, exponent = expr.as_base_exp()
        if exponent.is_Integer and 1 < exponent <= 4:
            return "(" + "*".join([self.parenthesize(base, 100)] * int(exponent)) + ")"
        return super()._print_Pow(expr, rational)


    def _print_Piecewise(self, expr):
        (value, condition), (otherwise, default) = expr.args
        assert default == sp.true
        return f"where({self._print(condition)}, {self._print(value)}, {self._print(otherwise)})"


class _C(C99CodePrinter):
    def _print_Pow(self, expr):
        base, exponent = expr.as_base_exp()
        if exponent.is_Integer and 1 < exponent <= 4:
            return "(" + "*".join([self.parenthesize(base, 100)] * int(exponent)) + ")"
        return super()._print_Pow(expr)


def numpy_code(expr: sp.Expr) -> str:
    return _NumPy({"fully_qualified_modules": False, "strict": True}).doprint(expr)


def c_code(expr: sp.Expr) -> str:
    return _C().doprint(sp.N(expr, 17) if expr.has(sp.pi) else expr)


def _template_kernel(k: Kernel) -> dict:
    size = 12 if k.is_vector else 144
    layout = ["0.0"] * size  # the C assignments, by row-major position
    for r, c, g, sign in k.positions:
        layout[r if k.is_vector else 12 * r + c] = f"{'-' if sign < 0 else ''}g{g}"
    # np.take index into [values, -values, 0] per element: the whole layout in one pass
    n_groups = len(k.groups)
    take = [2 * n_groups] * size
    for r, c, g, sign in k.positions:
        take[r if k.is_vector else 12 * r + c] = g if sign > 0 else g + n_groups
    uses_moments = bool(set(AREA + INERTIA) & set().union(
        *(e.free_symbols for e in k.groups), *(e.free_symbols for _, e in k.temporaries)))
    return {
        "name": k.name, "function": k.function, "title": k.title,
        "inputs": [str(s) for s in k.inputs],
        "temporaries": k.temporaries, "groups": k.groups, "is_vector": k.is_vector,
        "uses_moments": uses_moments, "c_layout": layout, "take_index": take,
    }


def context(ir: tuple[ElementMatrix, ...]) -> dict:
    """Template context of the kernel artifacts, from the representation ``ir``."""
    return {
        "kernels": [_template_kernel(k) for k in kernels(ir)],
        "moments": section_moments(),
        "area": [str(s) for s in AREA],
        "inertia": [str(s) for s in INERTIA],
    }
