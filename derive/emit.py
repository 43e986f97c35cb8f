"""Code generation and formatting: render the representation into the files of generated/.

``render(ir)`` takes the representation (``representation.build_all()``, built once)
and returns every artifact as bytes; ``write`` puts them on disk. Templates
(``derive/templates/<artifact>.<ext>.jinja``, prose in ``templates/partials/``) only
lay out structure; the numbers come from ``representation``, the kernels from
``codegen`` and the math strings from SymPy's printers. The Jinja environment is
strict (undefined names are errors). Nothing here reads a docstring.
"""

from __future__ import annotations

import json
from pathlib import Path

import jinja2
import sympy as sp

from . import codegen, kinematics, section
from .energy import CONSTANT_INPUTS
from .representation import ElementMatrix

TEMPLATES = Path(__file__).with_name("templates")
#: Every artifact: output name -> template name.
ARTIFACTS = {
    "__init__.py": "__init__.py.jinja",
    "coefficients.json": "coefficients.json.jinja",
    "appendix.md": "appendix.md.jinja",
    "appendix.tex": "appendix.tex.jinja",
    "derivation.md": "derivation.md.jinja",
    "kernels.py": "kernels.py.jinja",
    "kernels.h": "kernels.h.jinja",
    "kernels.c": "kernels.c.jinja",
    "kernels.cdef": "kernels.cdef.jinja",
}


def environment() -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        autoescape=False,
    )
    env.filters["json"] = lambda value: json.dumps(value, sort_keys=True, ensure_ascii=True)
    env.filters["latex"] = sp.latex
    env.filters["sstr"] = sp.sstr
    env.filters["np"] = codegen.numpy_code
    env.filters["c"] = codegen.c_code
    return env


# ---------------------------------------------------------------- context


def _monomial_names(matrix: ElementMatrix) -> list[str]:
    return [sp.sstr(m) for m in matrix.monomials]


def _shape_rows(shape: sp.Matrix) -> list[list[str]]:
    """A shape-function matrix as names, e.g. ['0', 'phi1', '-phi4', ...]."""
    names = {sp.expand(v): k for k, v in kinematics.SHAPE_FUNCTIONS.items()}
    rows = []
    for r in range(shape.rows):
        row = []
        for c in range(shape.cols):
            value = sp.expand(shape[r, c])
            if value == 0:
                row.append("0")
            elif value in names:
                row.append(names[value])
            else:
                row.append("-" + names[sp.expand(-value)])
        rows.append(row)
    return rows


def _polynomial(coefficients, names) -> str:
    """'269568 + 62208 a1 + 21888 a2' (zero terms left out)."""
    text = ""
    for c, name in zip(coefficients, names):
        if c == 0:
            continue
        body = str(abs(c)) if name == "1" else f"{abs(c)} {name}"
        if not text:
            text = ("-" if c < 0 else "") + body
        else:
            text += (" - " if c < 0 else " + ") + body
    return text


def _value_text(matrix: ElementMatrix, coefficients, l_power: int, tex: bool) -> str:
    """'M l^2 (6912 + 2592 a1)' or, for a vector, 'M [e_i (...) + e_j (...)]'."""
    lpart = "" if l_power == 0 else (" l" if l_power == 1 else (f" l^{{{l_power}}}" if tex else f" l^{l_power}"))
    section_names = ["1", *[sp.sstr(p) for p in matrix.section_parameters]]
    if tex:
        section_names = ["1", *[sp.latex(p) for p in matrix.section_parameters]]
    if not matrix.eccentricities:
        sign = "-" if next(c for c in coefficients if c) < 0 else ""
        magnitude = [-c for c in coefficients] if sign else list(coefficients)
        return f"{sign}M{lpart} ({_polynomial(magnitude, section_names)})"
    width = len(section_names)
    parts = []
    for i, e in enumerate(matrix.eccentricities):
        chunk = coefficients[i * width:(i + 1) * width]
        if any(chunk):
            name = sp.latex(e) if tex else sp.sstr(e)
            parts.append(f"{name} ({_polynomial(chunk, section_names)})")
    return f"M{lpart} [" + " + ".join(parts) + "]"


def _member_text(member, vector: str | None, tex: bool = False) -> str:
    sign = "-" if member.sign < 0 else ""
    if vector and tex:
        return f"{sign}\\{{{vector[0]}_{{{vector[1:]}{member.row}}}\\}}"
    if vector:
        return f"{sign}{{{vector}{member.row}}}"
    return f"{sign}({member.row},{member.col})"


def _matrix_context(matrix: ElementMatrix) -> dict:
    term = matrix.term
    vector = term.name if term.is_vector else None
    return {
        "name": term.name,
        "title": term.title,
        "equation": term.equation,
        "energy": term.energy,
        "reference": term.reference,
        "symmetry": term.symmetry,
        "constant": term.constant,
        "constant_tex": term.constant_tex,
        "l_power": matrix.l_power,
        "denominator": matrix.denominator,
        "degree": matrix.degree,
        "parameters": [sp.sstr(p) for p in matrix.parameters],
        "monomials": _monomial_names(matrix),
        "monomial_exponents": [[int(x) for x in e] for e in matrix._monomial_exponents],
        "entries": [[e.row, e.col, e.l_power, list(e.coefficients)] for e in matrix.entries],
        "groups": [
            {
                "members": [_member_text(m, vector) for m in g.members],
                "members_tex": [_member_text(m, vector, tex=True) for m in g.members],
                "text": _value_text(matrix, g.entry.coefficients, g.entry.l_power, tex=False),
                "tex": _value_text(matrix, g.entry.coefficients, g.entry.l_power, tex=True),
            }
            for g in matrix.groups
        ],
        "worked": _worked_example(matrix),
        "kernel": {"function": term.function, "inputs": list(term.kernel_inputs),
                   "shape": list(term.shape), "constant_inputs": list(CONSTANT_INPUTS[term.factor]),
                   "magnitude_factors": list(term.magnitude_factors)},
    }


def _worked_example(matrix: ElementMatrix) -> dict:
    """The integrand and result of the first stored entry, for the derivation log."""
    first = matrix.entries[0]
    r, c = first.row - 1, first.col - 1
    term = matrix.term
    left = term.left[:, r]
    right = term.right if term.is_vector else term.right[:, c]
    integrand = sp.expand(term.scale * (left.T * term.coupling * right)[0, 0] * term.weight)
    return {
        "row": first.row,
        "col": first.col,
        "integrand": sp.sstr(sp.collect(integrand, section.xi)),
        "integrand_tex": sp.latex(sp.collect(integrand, section.xi)),
        "result": sp.sstr(sp.factor_terms(matrix.exact[r, c])),
        "result_tex": sp.latex(sp.factor_terms(matrix.exact[r, c])),
    }


def context(ir: tuple[ElementMatrix, ...]) -> dict:
    """Template context of the tables and the derivation log, from the representation ``ir``."""
    shape_functions = {}
    for name, expr in kinematics.SHAPE_FUNCTIONS.items():
        shape_functions[name] = {"expr": sp.sstr(expr), "tex": sp.latex(expr)}
    return {
        "dofs": [{"index": d.index, "name": d.name, "description": d.description}
                 for d in kinematics.DOFS],
        "shape_functions": shape_functions,
        "shape_matrices": {
            "psi": _shape_rows(kinematics.PSI),
            "phi": _shape_rows(kinematics.PHI),
            "chi": _shape_rows(kinematics.CHI),
        },
        "section": {name: {"expr": sp.sstr(expr), "tex": sp.latex(expr)}
                    for name, expr in {"A_i": section.A_left, "I_i": section.I_left,
                                       **section.SECTION_COEFFICIENTS}.items()},
        "quarter_turn": [[int(x) for x in kinematics.N_PAIR.row(r)] for r in range(2)],
        "matrices": [_matrix_context(m) for m in ir],
    }


def render(ir: tuple[ElementMatrix, ...]) -> dict[str, bytes]:
    """Every generated file, by name, as bytes, from the representation ``ir``."""
    env = environment()
    ctx = {**context(ir), **codegen.context(ir)}
    files = {}
    for output, template in ARTIFACTS.items():
        text = env.get_template(template).render(template=template, **ctx)
        files[output] = text.encode("utf-8")
    return files


__all__ = ["ARTIFACTS", "context", "render"]
