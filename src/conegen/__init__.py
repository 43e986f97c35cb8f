"""conegen: the conical Timoshenko rotor element of Greenhill, Bickford & Nelson (1985).

The runtime reads the generated coefficient tables (``conegen.generated``) and
needs NumPy only; SymPy and Jinja2 are build-time tools of ``derive/``.
"""

from .element import (
    CONDENSED_DOFS,
    DOF_NAMES,
    BackendUnavailable,
    Cone,
    ElementEquations,
    ElementMatrices,
    ElementTable,
    InvalidInputType,
    Material,
    element_equations,
    element_matrices,
    iter_element_matrices,
    load_tables,
)

__all__ = [
    "BackendUnavailable",
    "CONDENSED_DOFS",
    "Cone",
    "DOF_NAMES",
    "ElementEquations",
    "ElementMatrices",
    "ElementTable",
    "InvalidInputType",
    "Material",
    "element_equations",
    "element_matrices",
    "iter_element_matrices",
    "load_tables",
]
__version__ = "0.2.0"
