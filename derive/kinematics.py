"""Degrees of freedom and shape functions, eqs (6)-(8) and the appendix (analysis stage).

The 12 coordinates of Thomas, Wilson & Wilson (1973), their layout and signs (the
ones that explain the most printed entries of the appendix), and the shape-function
rows psi, phi, chi. The layout is explained in ``templates/partials/kinematics.md.jinja``
(rendered into ``generated/derivation.md``); ``check_kinematics`` asserts it.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .section import xi

l = sp.Symbol("l", positive=True)


@dataclass(frozen=True)
class Dof:
    index: int
    name: str
    description: str


DOFS: tuple[Dof, ...] = (
    Dof(1, "v_i", "translation along Y at s = 0"),
    Dof(2, "w_i", "translation along Z at s = 0"),
    Dof(3, "B_i", "rotation about Y at s = 0 (B = -dw/ds without shear)"),
    Dof(4, "Gamma_i", "rotation about Z at s = 0 (Gamma = dv/ds without shear)"),
    Dof(5, "v_j", "translation along Y at s = l"),
    Dof(6, "w_j", "translation along Z at s = l"),
    Dof(7, "B_j", "rotation about Y at s = l"),
    Dof(8, "Gamma_j", "rotation about Z at s = l"),
    Dof(9, "beta_i", "shear coordinate, XY plane, s = 0: Gamma - dv/ds = -gamma_xy"),
    Dof(10, "gamma_i", "shear coordinate, XZ plane, s = 0: -(B + dw/ds) = -gamma_xz"),
    Dof(11, "beta_j", "shear coordinate, XY plane, s = l"),
    Dof(12, "gamma_j", "shear coordinate, XZ plane, s = l"),
)
N_DOF = len(DOFS)

# Translation shape functions, eq (6): the cubic Hermite polynomials.
psi1 = 1 - 3 * xi**2 + 2 * xi**3
psi2 = l * (xi - 2 * xi**2 + xi**3)
psi3 = 3 * xi**2 - 2 * xi**3
psi4 = l * (-(xi**2) + xi**3)
# Rotation shape functions, eq (7).
phi1 = 6 * (xi - xi**2) / l
phi2 = 1 - 4 * xi + 3 * xi**2
phi3 = -2 * xi + 3 * xi**2
phi4 = 3 * xi - 3 * xi**2
# Shear shape functions, eq (8).
chi1 = 1 - xi
chi2 = xi

SHAPE_FUNCTIONS: dict[str, sp.Expr] = {
    "psi1": psi1, "psi2": psi2, "psi3": psi3, "psi4": psi4,
    "phi1": phi1, "phi2": phi2, "phi3": phi3, "phi4": phi4,
    "chi1": chi1, "chi2": chi2,
}

_ = sp.Integer(0)
#: [psi], eq (6): rows give v (along Y) and w (along Z).
PSI = sp.Matrix([
    [psi1, _, _, psi2, psi3, _, _, psi4, -psi2, _, -psi4, _],
    [_, psi1, -psi2, _, _, psi3, -psi4, _, _, -psi2, _, -psi4],
])
#: [phi], eq (7): rows give B (about Y) and Gamma (about Z).
PHI = sp.Matrix([
    [_, phi1, phi2, _, _, -phi1, phi3, _, _, -phi4, _, -phi4],
    [-phi1, _, _, phi2, phi1, _, _, phi3, phi4, _, phi4, _],
])
#: [chi], eq (8): rows give the shear coordinates of the XY and XZ planes.
CHI = sp.Matrix([
    [_, _, _, _, _, _, _, _, chi1, _, chi2, _],
    [_, _, _, _, _, _, _, _, _, chi1, _, chi2],
])

#: The paper's [N] = [[0, -1], [1, 0]] on one vector pair, and its 12 x 12 block form.
N_PAIR = sp.Matrix([[0, -1], [1, 0]])
N_BLOCK = sp.diag(*([N_PAIR] * (N_DOF // 2)))


def d_ds(expr: sp.Expr) -> sp.Expr:
    """d/ds = (1/l) d/dxi."""
    return sp.diff(expr, xi) / l


def check_kinematics() -> None:
    """Assert the Thomas-Wilson-Wilson relations the layout above states."""
    v, w = PSI[0, :], PSI[1, :]
    B, Gamma = PHI[0, :], PHI[1, :]
    beta, gamma = CHI[0, :], CHI[1, :]
    zero = sp.zeros(1, N_DOF)
    # The shear coordinates are exactly the shear fields.
    assert (Gamma - v.applyfunc(d_ds) - beta).applyfunc(sp.expand) == zero
    assert (-(B + w.applyfunc(d_ds)) - gamma).applyfunc(sp.expand) == zero
    # Nodal values: each coordinate is the field value at its end.
    ends = {0: {"v": 1, "w": 2, "B": 3, "Gamma": 4, "beta": 9, "gamma": 10},
            1: {"v": 5, "w": 6, "B": 7, "Gamma": 8, "beta": 11, "gamma": 12}}
    fields = {"v": v, "w": w, "B": B, "Gamma": Gamma, "beta": beta, "gamma": gamma}
    for end, dofs in ends.items():
        for field, dof in dofs.items():
            row = fields[field].subs(xi, end)
            expected = sp.zeros(1, N_DOF)
            expected[dof - 1] = 1
            assert row == expected, (field, end)
    # Covariance: a quarter turn of the coordinates is a quarter turn of the fields.
    for shape in (PSI, PHI, CHI):
        assert (shape * N_BLOCK - N_PAIR * shape).applyfunc(sp.expand) == sp.zeros(2, N_DOF)
