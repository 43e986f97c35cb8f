"""Energies, dissipation and unbalance work of the element (analysis stage).

The pages of the paper that state these are missing from the seed; they are
rebuilt here from the literature the paper cites, in its notation (mu mass per
unit volume, k shear form factor, P constant axial load, Omega spin speed):

Kinetic energy, Nelson & McVaugh (1976) and Nelson (1980), with the polar moment
I_p = 2 I of the circular section:

    E_K = 1/2 int mu A (v'^2 + w'^2) ds  + 1/2 int mu I (B'^2 + Gamma'^2) ds
          - Omega int mu I_p Gamma' B ds  (+ 1/2 Omega^2 int mu I_p ds, constant)

(' is d/dt here). Potential energy, Nelson (1980) with the shear coordinates of
Thomas, Wilson & Wilson (1973); the axial load P is positive in tension:

    E_P = 1/2 int E I (B_s^2 + Gamma_s^2) ds          (bending, B_s = dB/ds)
        + 1/2 int k G A (beta^2 + gamma^2) ds          (shear, chi q)
        + 1/2 int P (v_s^2 + w_s^2) ds                 (axial load)

Internal damping, Zorzi & Nelson (1977): the material damps the strain *rate
seen in the rotating frame*. With q = R p and [R] = cos(Omega t) I + sin(Omega t)
N (appendix), that rate is R (q' - Omega N q) in fixed coordinates, so the
dissipation function of a viscous coefficient eta_v is

    E_D = 1/2 eta_v (q' - Omega N q)^T (K_B + K_S) (q' - Omega N q).

Its generalized force gives the damping matrix eta_v (K_B + K_S) and the
circulation matrices K_C = int E I phi_s^T N phi_s ds + int k G A chi^T N chi ds
(= (K_B + K_S) N). Hysteretic damping eta_h enters through the same matrices with
an equivalent viscous coefficient (see ``conegen`` for the equations of motion).

Unbalance, the mass-centre eccentricity (e, f) along the rotating (y, z) axes,
linear between the ends: the inertia force per unit length is
mu A Omega^2 (e cos - f sin, e sin + f cos)(Omega t) in (Y, Z), whose virtual work
gives {Q} = Qc cos(Omega t) + Qs sin(Omega t).

Equations of motion of one element in fixed coordinates (Nelson 1980 form):

    (MT + MR) q'' + (eta (K_B + K_S) - Omega G) q'
        + (K_B + K_S + K_A - eta Omega K_C) q = Qc cos + Qs sin.

In rotating coordinates (q = R p) the translational kinetic energy
1/2 int mu A |p' + Omega N p|^2 has the cross term Omega p'^T MTC p with
MTC = 2 int mu A psi^T N psi ds = 2 [N][MT], the matrix the seed's [MT] listing
matches (all members but the misprinted (6,5)) under the best reading of its
illegible prefactor, mu A_i l / 9!; read as mu A_i l / (2 9!), the listing is
[N][MT] (``conegen audit``). The rotatory analogue 2 [N][MR] is G itself (I_p = 2 I).

Every matrix is a bilinear form c int_0^l L^T W C R ds of two field rows L, R
(a shape-function matrix or its s-derivative), a 2 x 2 coupling C (identity, or
the quarter turn N) and a section polynomial W (A/A_i, I/I_i or 1).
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


@dataclass(frozen=True)
class Term:
    """One energy term and the matrix (or vector) it yields."""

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
    scale: int = 1  # integer factor from the energy (2 for I_p = 2 I)
    reference: str = ""

    @property
    def is_vector(self) -> bool:
        return self.symmetry == "vector"


def _ds(matrix: sp.Matrix) -> sp.Matrix:
    return matrix.applyfunc(kin.d_ds)


TERMS: tuple[Term, ...] = (
    Term("MT", "Element translational mass matrix", "15(a)",
         "1/2 int mu A (v_t^2 + w_t^2) ds", "mu*A_i", r"\mu A_i",
         area_shape, kin.PSI, kin.PSI, IDENTITY, "symmetric",
         reference="Nelson & McVaugh (1976); Nelson (1980)"),
    Term("MR", "Element rotatory mass matrix", "15(b)",
         "1/2 int mu I (B_t^2 + Gamma_t^2) ds", "mu*I_i", r"\mu I_i",
         inertia_shape, kin.PHI, kin.PHI, IDENTITY, "symmetric",
         reference="Nelson & McVaugh (1976); Nelson (1980)"),
    Term("G", "Element gyroscopic matrix", "",
         "-Omega int mu I_p Gamma_t B ds, I_p = 2 I", "mu*I_i", r"\mu I_i",
         inertia_shape, kin.PHI, kin.PHI, kin.N_PAIR, "skew", scale=2,
         reference="Nelson & McVaugh (1976); Nelson (1980)"),
    Term("MTC", "Element translational Coriolis matrix, rotating frame", "",
         "Omega int mu A (v w_t - w v_t) ds, the cross term of 1/2 int mu A |p_t + Omega N p|^2",
         "mu*A_i", r"\mu A_i",
         area_shape, kin.PSI, kin.PSI, kin.N_PAIR, "skew", scale=2,
         reference="rotating-frame kinetic energy; the seed's listing under MT (2 [N][MT] "
                   "under the best reading of its illegible prefactor)"),
    Term("KB", "Element bending stiffness matrix", "",
         "1/2 int E I (B_s^2 + Gamma_s^2) ds", "E*I_i", r"E I_i",
         inertia_shape, _ds(kin.PHI), _ds(kin.PHI), IDENTITY, "symmetric",
         reference="Nelson (1980); Thomas, Wilson & Wilson (1973)"),
    Term("KS", "Element shear stiffness matrix", "",
         "1/2 int k G A (beta^2 + gamma^2) ds", "k*G*A_i", r"k G A_i",
         area_shape, kin.CHI, kin.CHI, IDENTITY, "symmetric",
         reference="Thomas, Wilson & Wilson (1973); Nelson (1980)"),
    Term("KA", "Element axial load stiffness matrix", "",
         "1/2 int P (v_s^2 + w_s^2) ds, P > 0 in tension", "P", r"P",
         sp.Integer(1), _ds(kin.PSI), _ds(kin.PSI), IDENTITY, "symmetric",
         reference="Nelson & McVaugh (1976); Nelson (1980)"),
    Term("KCB", "Element circulation matrix, bending part", "",
         "E_D = 1/2 eta (q_t - Omega N q)^T K_B (q_t - Omega N q)", "E*I_i", r"E I_i",
         inertia_shape, _ds(kin.PHI), _ds(kin.PHI), kin.N_PAIR, "skew",
         reference="Zorzi & Nelson (1977); Ozguven & Ozkan (1984)"),
    Term("KCS", "Element circulation matrix, shear part", "",
         "E_D = 1/2 eta (q_t - Omega N q)^T K_S (q_t - Omega N q)", "k*G*A_i", r"k G A_i",
         area_shape, kin.CHI, kin.CHI, kin.N_PAIR, "skew",
         reference="Zorzi & Nelson (1977); Ozguven & Ozkan (1984)"),
    Term("Qc", "Element unbalance force vector, cosine part", "",
         "int mu A Omega^2 (e, f) . (v, w) ds", "Omega^2*mu*A_i", r"\Omega^2 \mu A_i",
         area_shape, kin.PSI, sp.Matrix([e_field, f_field]), IDENTITY, "vector",
         reference="Greenhill, Bickford & Nelson (1985), appendix"),
    Term("Qs", "Element unbalance force vector, sine part", "",
         "int mu A Omega^2 (-f, e) . (v, w) ds", "Omega^2*mu*A_i", r"\Omega^2 \mu A_i",
         area_shape, kin.PSI, sp.Matrix([-f_field, e_field]), IDENTITY, "vector",
         reference="Greenhill, Bickford & Nelson (1985), appendix"),
)
