"""Energy terms of the element, and the matrix and kernel each yields (analysis stage).

Every ``Term`` is one energy, dissipation or work term, rebuilt from Nelson & McVaugh
(1976), Nelson (1980), Thomas, Wilson & Wilson (1973) and Zorzi & Nelson (1977) in the
paper's notation, as a bilinear form c int_0^l L^T W C R ds of two field rows, a 2 x 2
coupling and a section polynomial. It also carries the facts every later stage and the
runtime read about its matrix (``generated/coefficients.json``): the kernel's function
name, inputs and output shape, the physical constant and the magnitude factors of the
range check. The energies and the equations of motion they give are stated in
``templates/partials/energy.md.jinja`` (rendered into ``generated/derivation.md``).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import kinematics as kin
from .section import area_shape, inertia_shape, xi

IDENTITY = sp.eye(2)
e_i, e_j, f_i, f_j = sp.symbols("e_i e_j f_i f_j")
ECCENTRICITY = (e_i, e_j, f_i, f_j)
e_field = e_i * (1 - xi) + e_j * xi
f_field = f_i * (1 - xi) + f_j * xi


#: Kernel inputs of the geometry, in signature order (every kernel of a section-weighted term).
GEOMETRY_INPUTS = ("ri", "Ri", "rj", "Rj", "length")
#: Material or load factor of a term's constant -> the kernel inputs whose product it is.
CONSTANT_INPUTS = {"rho": ("rho",), "E": ("E",), "Gk": ("G", "kappa"), "P": ("P",)}


@dataclass(frozen=True)
class Term:
    """One energy term, the matrix (or vector) it yields, and that matrix's kernel."""

    name: str
    title: str
    equation: str  # the paper's equation number for the matrix, where known
    energy: str  # the energy term, plain text
    constant: str  # physical prefactor, e.g. "mu*A_i"
    constant_tex: str
    weight: sp.Expr  # section polynomial in xi
    left: sp.Matrix  # 2 x 12 field rows
    right: sp.Matrix  # 2 x 12 field rows, or 2 x 1 load for a vector
    coupling: sp.Matrix
    symmetry: str  # "symmetric", "skew" or "vector"
    function: str  # the kernel's function name, e.g. "translational_mass"
    factor: str  # the material or load factor of the constant, a key of CONSTANT_INPUTS
    scale: int = 1  # integer factor from the energy (2 for I_p = 2 I)
    reference: str = ""

    @property
    def is_vector(self) -> bool:
        return self.symmetry == "vector"

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the kernel's output for one element."""
        return (kin.N_DOF,) if self.is_vector else (kin.N_DOF, kin.N_DOF)

    @property
    def section(self) -> str | None:
        """"area" or "inertia", the section the weight follows, or None (a constant weight)."""
        return {area_shape: "area", inertia_shape: "inertia"}.get(self.weight)

    @property
    def kernel_inputs(self) -> tuple[str, ...]:
        """The kernel's inputs in signature order: geometry, constant, eccentricities."""
        geometry = GEOMETRY_INPUTS if self.section else ("length",)
        loads = tuple(str(e) for e in ECCENTRICITY) if self.is_vector else ()
        return (*geometry, *CONSTANT_INPUTS[self.factor], *loads)

    @property
    def magnitude_factors(self) -> tuple[str, ...]:
        """The magnitudes whose product (with powers of l) every entry carries: the
        constant's factor, the section scale, and the eccentricity of a vector."""
        return (self.factor, *((self.section,) if self.section else ()),
                *(("e",) if self.is_vector else ()))


def _ds(matrix: sp.Matrix) -> sp.Matrix:
    return matrix.applyfunc(kin.d_ds)


TERMS: tuple[Term, ...] = (
    Term("MT", "Element translational mass matrix", "15(a)",
         "1/2 int mu A (v_t^2 + w_t^2) ds", "mu*A_i", r"\mu A_i",
         area_shape, kin.PSI, kin.PSI, IDENTITY, "symmetric",
         function="translational_mass", factor="rho",
         reference="Nelson & McVaugh (1976); Nelson (1980)"),
    Term("MR", "Element rotatory mass matrix", "15(b)",
         "1/2 int mu I (B_t^2 + Gamma_t^2) ds", "mu*I_i", r"\mu I_i",
         inertia_shape, kin.PHI, kin.PHI, IDENTITY, "symmetric",
         function="rotatory_mass", factor="rho",
         reference="Nelson & McVaugh (1976); Nelson (1980)"),
    Term("G", "Element gyroscopic matrix", "",
         "-Omega int mu I_p Gamma_t B ds, I_p = 2 I", "mu*I_i", r"\mu I_i",
         inertia_shape, kin.PHI, kin.PHI, kin.N_PAIR, "skew",
         function="gyroscopic", factor="rho", scale=2,
         reference="Nelson & McVaugh (1976); Nelson (1980)"),
    Term("MTC", "Element translational Coriolis matrix, rotating frame", "",
         "Omega int mu A (v w_t - w v_t) ds, the cross term of 1/2 int mu A |p_t + Omega N p|^2",
         "mu*A_i", r"\mu A_i",
         area_shape, kin.PSI, kin.PSI, kin.N_PAIR, "skew",
         function="translational_coriolis", factor="rho", scale=2,
         reference="rotating-frame kinetic energy; the seed's listing under MT (2 [N][MT] "
                   "under the best reading of its illegible prefactor)"),
    Term("KB", "Element bending stiffness matrix", "",
         "1/2 int E I (B_s^2 + Gamma_s^2) ds", "E*I_i", r"E I_i",
         inertia_shape, _ds(kin.PHI), _ds(kin.PHI), IDENTITY, "symmetric",
         function="bending_stiffness", factor="E",
         reference="Nelson (1980); Thomas, Wilson & Wilson (1973)"),
    Term("KS", "Element shear stiffness matrix", "",
         "1/2 int k G A (beta^2 + gamma^2) ds", "k*G*A_i", r"k G A_i",
         area_shape, kin.CHI, kin.CHI, IDENTITY, "symmetric",
         function="shear_stiffness", factor="Gk",
         reference="Thomas, Wilson & Wilson (1973); Nelson (1980)"),
    Term("KA", "Element axial load stiffness matrix", "",
         "1/2 int P (v_s^2 + w_s^2) ds, P > 0 in tension", "P", r"P",
         sp.Integer(1), _ds(kin.PSI), _ds(kin.PSI), IDENTITY, "symmetric",
         function="axial_load_stiffness", factor="P",
         reference="Nelson & McVaugh (1976); Nelson (1980)"),
    Term("KCB", "Element circulation matrix, bending part", "",
         "E_D = 1/2 eta (q_t - Omega N q)^T K_B (q_t - Omega N q)", "E*I_i", r"E I_i",
         inertia_shape, _ds(kin.PHI), _ds(kin.PHI), kin.N_PAIR, "skew",
         function="circulation_bending", factor="E",
         reference="Zorzi & Nelson (1977); Ozguven & Ozkan (1984)"),
    Term("KCS", "Element circulation matrix, shear part", "",
         "E_D = 1/2 eta (q_t - Omega N q)^T K_S (q_t - Omega N q)", "k*G*A_i", r"k G A_i",
         area_shape, kin.CHI, kin.CHI, kin.N_PAIR, "skew",
         function="circulation_shear", factor="Gk",
         reference="Zorzi & Nelson (1977); Ozguven & Ozkan (1984)"),
    Term("Qc", "Element unbalance force vector, cosine part", "",
         "int mu A Omega^2 (e, f) . (v, w) ds", "Omega^2*mu*A_i", r"\Omega^2 \mu A_i",
         area_shape, kin.PSI, sp.Matrix([e_field, f_field]), IDENTITY, "vector",
         function="unbalance_cosine", factor="rho",
         reference="Greenhill, Bickford & Nelson (1985), appendix"),
    Term("Qs", "Element unbalance force vector, sine part", "",
         "int mu A Omega^2 (-f, e) . (v, w) ds", "Omega^2*mu*A_i", r"\Omega^2 \mu A_i",
         area_shape, kin.PSI, sp.Matrix([-f_field, e_field]), IDENTITY, "vector",
         function="unbalance_sine", factor="rho",
         reference="Greenhill, Bickford & Nelson (1985), appendix"),
)
