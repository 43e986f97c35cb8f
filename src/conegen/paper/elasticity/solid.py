"""The 3D elasticity model of Example 3: the cone's quarter-model mesh, assembly and solution, and the
exact-in-theta harmonic reference; one mesh each, giving the (v, Gamma) flexibility."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
import skfem
from scipy.spatial import cKDTree
from scipy.special import betainc
from threadpoolctl import threadpool_limits

MEAN_RADIUS = 0.02  # m, mean radius at the fixed end (paper)
THICKNESS = 0.01  # m, wall thickness normal to the wall (paper)
E, NU = 2.07e11, 0.3  # Pa, - (chosen steel, as Example 2)
TERMS = ("K11", "K12", "K22")
QUADRATURE = 5  # Gauss order: 3 points per direction, exact for the affine triquadratic stiffness
AXIAL_GRADING = (3.0, 2.0)  # beta-map exponents at the clamped and loaded faces
RADIAL_GRADING = 2.0  # eta-map exponent at both surfaces
_ON = 1e-12  # tolerance of "on a boundary" in the reference coordinates (nodes are >= 1e-6 apart)



@dataclass(frozen=True)
class ConeGeometry:
    """A hollow cone of Example 2: half-angle (deg), axial length, mean radius at x = 0 and normal thickness (m)."""

    angle_deg: float
    length: float
    mean_radius: float = MEAN_RADIUS
    thickness: float = THICKNESS

    def __post_init__(self) -> None:
        if not (0.0 <= self.angle_deg < 90.0 and self.length > 0 and self.thickness > 0):
            raise ValueError(f"ConeGeometry: need 0 <= angle < 90, length > 0, thickness > 0 ({self})")
        if self.radii(0.0)[0] <= 0:
            raise ValueError(f"ConeGeometry: the wall reaches the axis at the fixed end ({self})")

    @property
    def radial_thickness(self) -> float:
        return self.thickness / math.cos(math.radians(self.angle_deg))

    def radii(self, x):
        """Inner and outer radius at axial position x (m)."""
        mean = self.mean_radius + np.asarray(x, dtype=float) * math.tan(math.radians(self.angle_deg))
        return mean - self.radial_thickness / 2, mean + self.radial_thickness / 2

    def radius(self, x, eta):
        """Radius at axial x and normalized wall position eta in [-1/2, 1/2] (inner to outer)."""
        return self.radii(x)[0] + (np.asarray(eta) + 0.5) * self.radial_thickness


@dataclass(frozen=True)
class MeshSpec:
    """Element counts of the coarsest quarter-model mesh, and the number of levels (axial and radial doubled)."""

    axial: int = 8
    circumferential: int = 4
    radial: int = 2
    levels: int = 3

    def __post_init__(self) -> None:
        if min(self.axial, self.circumferential, self.radial) < 1 or self.levels < 3:
            raise ValueError(f"MeshSpec: counts >= 1 and levels >= 3 (Richardson needs three) ({self})")

    def level(self, k: int) -> tuple[int, int, int]:
        return self.axial * 2 ** k, self.circumferential, self.radial * 2 ** k


#: The harmonic reference's (axial, radial) mesh; its error indicator is the change from half the counts.
HARMONIC_MESH = (128, 32)


# --------------------------------------------------------------------------- meshes

def _axial_nodes(n: int) -> np.ndarray:
    return betainc(*AXIAL_GRADING, np.linspace(0.0, 1.0, n + 1))


def _radial_nodes(n: int) -> np.ndarray:
    e = np.linspace(-1.0, 1.0, n + 1)
    return 0.5 * np.sign(e) * (1.0 - (1.0 - np.abs(e)) ** RADIAL_GRADING)


def _solid_mesh(geometry: ConeGeometry, axial: int, circumferential: int, radial: int):
    """The quarter cone as a MeshHex2, and the reference (xi, theta, eta) of its nodes (the dof numbering)."""
    box = skfem.MeshHex1.init_tensor(_axial_nodes(axial), np.linspace(0.0, np.pi / 2, circumferential + 1),
                                     _radial_nodes(radial))
    reference = skfem.MeshHex2.from_mesh(box).doflocs
    xi, theta, eta = reference
    x = geometry.length * xi
    r = geometry.radius(x, eta)
    mesh = skfem.MeshHex2(np.vstack((x, r * np.cos(theta), r * np.sin(theta))), box.t)
    return mesh, reference


def _face_mesh(geometry: ConeGeometry, circumferential: int, radial: int):
    """The loaded face x = L (a quarter annulus) as a MeshQuad2 in (y, z), and the (theta, eta) of its nodes."""
    square = skfem.MeshQuad1.init_tensor(np.linspace(0.0, np.pi / 2, circumferential + 1), _radial_nodes(radial))
    reference = skfem.MeshQuad2.from_mesh(square).doflocs
    theta, eta = reference
    r = geometry.radius(geometry.length, eta)
    return skfem.MeshQuad2(np.vstack((r * np.cos(theta), r * np.sin(theta))), square.t), reference


def _match(points: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Indices into ``points`` (d, n) of each column of ``targets`` (d, m), which must coincide."""
    distance, index = cKDTree(points.T).query(targets.T)
    if distance.max(initial=0.0) > 1e-12:
        raise RuntimeError(f"face nodes do not coincide with the solid's (off by {distance.max():.2e})")
    return index


# --------------------------------------------------------------------------- assembly and solution

def _lame(young: float, nu: float) -> tuple[float, float]:
    return young * nu / ((1 + nu) * (1 - 2 * nu)), young / (2 * (1 + nu))


def _assemble(element_dofs: np.ndarray, strain: Callable[[slice], np.ndarray], weights: np.ndarray,
              D: np.ndarray, ndofs: int, block: int = 256) -> sp.csr_matrix:
    """K = sum_e int B^T D B: ``strain(elements)`` gives B (E, Q, strains, local dofs), global dofs 3 node + comp."""
    n_local = 3 * element_dofs.shape[0]
    dofs = (3 * element_dofs[:, None, :] + np.arange(3)[None, :, None]).reshape(n_local, -1).T.astype(np.int32)
    rows, cols, values = [], [], []
    for start in range(0, dofs.shape[0], block):
        part = slice(start, min(start + block, dofs.shape[0]))
        B = strain(part)
        n, q, k = B.shape[:3]
        DB = np.einsum("kl,eqld->eqkd", D, B) * weights[part][:, :, None, None]
        with threadpool_limits(limits=1, user_api="blas"):
            local = B.reshape(n, q * k, n_local).transpose(0, 2, 1) @ DB.reshape(n, q * k, n_local)
        g = dofs[part]
        rows.append(np.repeat(g, n_local, axis=1).ravel())
        cols.append(np.tile(g, (1, n_local)).ravel())
        values.append(local.ravel())
    return sp.csr_matrix((np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(ndofs, ndofs))


def _elastic_matrix(young: float, nu: float) -> np.ndarray:
    """Voigt D for strains (e11, e22, e33, g12, g13, g23) (engineering shear)."""
    lam, mu = _lame(young, nu)
    D = np.diag([2 * mu] * 3 + [mu] * 3)
    D[:3, :3] += lam
    return D


def _flexibility(K: sp.csr_matrix, G: np.ndarray, fixed: np.ndarray, symmetry_factor: float) -> np.ndarray:
    """f = factor G^T K^-1 G over the free dofs (SuperLU, minimum-degree ordering of K + K^T).

    BLAS is held to one thread here and in the assembly: on a shared 2-core machine
    OpenBLAS' second thread spin-waits and slows the small dense kernels 10 to 50 fold.
    """
    free = np.setdiff1d(np.arange(K.shape[0]), fixed)
    Kf = K[free][:, free].tocsc()
    Gf = G[free]
    with threadpool_limits(limits=1, user_api="blas"):
        lu = spla.splu(Kf, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
        return symmetry_factor * (Gf.T @ lu.solve(Gf))


@dataclass(frozen=True)
class LevelResult:
    """One mesh: element counts (axial, circumferential, radial), dofs, flexibility [[f11, f12], [f21, f22]], seconds."""

    counts: tuple[int, ...]
    dofs: int
    flexibility: tuple[tuple[float, float], tuple[float, float]]
    seconds: float

    @property
    def stiffness(self) -> np.ndarray:
        return np.linalg.inv(np.array(self.flexibility))

    @property
    def reciprocity(self) -> float:
        """|f12 - f21| / sqrt(f11 f22): zero up to the solver's rounding (the loads are work-conjugate)."""
        f = np.array(self.flexibility)
        return float(abs(f[0, 1] - f[1, 0]) / math.sqrt(f[0, 0] * f[1, 1]))


def solid_flexibility(geometry: ConeGeometry, young: float, nu: float, axial: int, circumferential: int,
                      radial: int) -> LevelResult:
    """The 3D quarter-model flexibility of the (v, Gamma) pair (m/N, 1/N, rad/(N m)) on one mesh."""
    start = time.perf_counter()
    mesh, reference = _solid_mesh(geometry, axial, circumferential, radial)
    basis = skfem.Basis(mesh, skfem.ElementHex2(), intorder=QUADRATURE)
    if not np.allclose(basis.doflocs, mesh.doflocs, rtol=0, atol=1e-14):
        raise RuntimeError("the basis' dof numbering differs from the mesh's nodes")
    grads = np.stack([basis.basis[a][0].grad for a in range(basis.Nbfun)], axis=-1)  # (3, E, Q, nodes)

    def strain(part: slice) -> np.ndarray:
        g = grads[:, part]
        B = np.zeros(g.shape[1:3] + (6, g.shape[3], 3))
        for i in range(3):
            B[:, :, i, :, i] = g[i]
        for k, (i, j) in enumerate(((0, 1), (0, 2), (1, 2)), start=3):
            B[:, :, k, :, i] = g[j]
            B[:, :, k, :, j] = g[i]
        return B.reshape(B.shape[:3] + (-1,))

    n_nodes = int(basis.N)
    K = _assemble(basis.element_dofs, strain, basis.dx, _elastic_matrix(young, nu), 3 * n_nodes)
    xi, theta, _ = reference
    clamped = np.flatnonzero(np.isclose(xi, 0.0, rtol=0, atol=_ON))
    plane_z0 = np.flatnonzero(np.isclose(theta, 0.0, rtol=0, atol=_ON))  # z = 0: symmetric, u_z = 0
    plane_y0 = np.flatnonzero(np.isclose(theta, np.pi / 2, rtol=0, atol=_ON))  # y = 0: antisymmetric, u_x = u_z = 0
    fixed = np.unique(np.concatenate([3 * clamped, 3 * clamped + 1, 3 * clamped + 2, 3 * plane_z0 + 2,
                                      3 * plane_y0, 3 * plane_y0 + 2]))
    face, face_reference = _face_mesh(geometry, circumferential, radial)
    loaded = np.flatnonzero(np.isclose(xi, 1.0, rtol=0, atol=_ON))
    nodes = loaded[_match(reference[1:, loaded], face_reference)]
    fb = skfem.Basis(face, skfem.ElementQuad2(), intorder=QUADRATURE)
    if not np.allclose(fb.doflocs, face.doflocs, rtol=0, atol=1e-14):
        raise RuntimeError("the face basis' dof numbering differs from the face mesh's nodes")
    area = 4 * skfem.Functional(lambda w: 1.0 + 0.0 * w.x[0]).assemble(fb)
    inertia = 4 * skfem.Functional(lambda w: w.x[0] ** 2).assemble(fb)
    G = np.zeros((3 * n_nodes, 2))
    G[3 * nodes + 1, 0] = skfem.LinearForm(lambda v, w: v).assemble(fb) / area  # t_y = F / A
    G[3 * nodes, 1] = -skfem.LinearForm(lambda v, w: v * w.x[0]).assemble(fb) / inertia  # t_x = -M y / I
    f = _flexibility(K, G, fixed, symmetry_factor=4.0)
    return LevelResult((axial, circumferential, radial), 3 * n_nodes - fixed.size, _pair(f),
                       time.perf_counter() - start)


def harmonic_flexibility(geometry: ConeGeometry, young: float, nu: float, axial: int, radial: int) -> LevelResult:
    """The same flexibility from the n = 1 circumferential harmonic (exact in theta) on a Q2 (x, r) mesh.

    u_x = U cos, u_r = V cos, u_theta = W sin (theta from the y axis); the strains
    (e_xx, e_rr, e_tt, g_xr, g_xt, g_rt) = (U_x, V_r, (V + W)/r, U_r + V_x) cos and
    (W_x - U/r, W_r - (V + W)/r) sin, integrated over theta (pi each) with r dr dx.
    """
    start = time.perf_counter()
    square = skfem.MeshQuad1.init_tensor(_axial_nodes(axial), _radial_nodes(radial))
    xi, eta = skfem.MeshQuad2.from_mesh(square).doflocs
    x = geometry.length * xi
    mesh = skfem.MeshQuad2(np.vstack((x, geometry.radius(x, eta))), square.t)
    basis = skfem.Basis(mesh, skfem.ElementQuad2(), intorder=QUADRATURE + 1)
    if not np.allclose(basis.doflocs, mesh.doflocs, rtol=0, atol=1e-14):
        raise RuntimeError("the basis' dof numbering differs from the mesh's nodes")
    value = np.stack([np.asarray(basis.basis[a][0]) for a in range(basis.Nbfun)], axis=-1)  # (E, Q, nodes)
    grads = np.stack([basis.basis[a][0].grad for a in range(basis.Nbfun)], axis=-1)  # (2, E, Q, nodes)
    radius = basis.mapping.F(basis.X)[1]

    def strain(part: slice) -> np.ndarray:
        n, dx, dr = value[part] / radius[part][..., None], grads[0, part], grads[1, part]
        B = np.zeros(n.shape[:2] + (6, n.shape[2], 3))
        B[:, :, 0, :, 0] = dx
        B[:, :, 1, :, 1] = dr
        B[:, :, 2, :, 1] = B[:, :, 2, :, 2] = n
        B[:, :, 3, :, 0], B[:, :, 3, :, 1] = dr, dx
        B[:, :, 4, :, 0], B[:, :, 4, :, 2] = -n, dx
        B[:, :, 5, :, 1], B[:, :, 5, :, 2] = -n, dr - n
        return B.reshape(B.shape[:3] + (-1,))

    n_nodes = int(basis.N)
    K = _assemble(basis.element_dofs, strain, np.pi * radius * basis.dx, _elastic_matrix(young, nu), 3 * n_nodes)
    clamped = np.flatnonzero(np.isclose(xi, 0.0, rtol=0, atol=_ON))
    fixed = np.concatenate([3 * clamped, 3 * clamped + 1, 3 * clamped + 2])
    loaded = np.flatnonzero(np.isclose(xi, 1.0, rtol=0, atol=_ON))
    line = skfem.MeshLine1.init_tensor(np.sort(geometry.radius(geometry.length, _radial_nodes(radial))))
    lb = skfem.Basis(line, skfem.ElementLineP2(), intorder=QUADRATURE + 3)
    nodes = loaded[_match(mesh.doflocs[1:, loaded], lb.doflocs)]
    area = 2 * np.pi * skfem.Functional(lambda w: w.x[0]).assemble(lb)
    inertia = np.pi * skfem.Functional(lambda w: w.x[0] ** 3).assemble(lb)
    ring = np.pi * skfem.LinearForm(lambda v, w: v * w.x[0]).assemble(lb)  # int N cos^2 r dr dtheta
    G = np.zeros((3 * n_nodes, 2))
    G[3 * nodes + 1, 0], G[3 * nodes + 2, 0] = ring / area, -ring / area  # t_r = t_y cos, t_theta = -t_y sin
    G[3 * nodes, 1] = -np.pi * skfem.LinearForm(lambda v, w: v * w.x[0] ** 2).assemble(lb) / inertia
    f = _flexibility(K, G, fixed, symmetry_factor=1.0)
    return LevelResult((axial, radial), 3 * n_nodes - fixed.size, _pair(f), time.perf_counter() - start)


def _pair(f: np.ndarray) -> tuple[tuple[float, float], tuple[float, float]]:
    return ((float(f[0, 0]), float(f[0, 1])), (float(f[1, 0]), float(f[1, 1])))


def stiffness_terms(K: np.ndarray) -> tuple[float, float, float]:
    """(K11, K12, K22) of a 2 x 2 stiffness (K12 from the symmetric part)."""
    return float(K[0, 0]), float(0.5 * (K[0, 1] + K[1, 0])), float(K[1, 1])

