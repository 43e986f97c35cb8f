"""Example 3 of the paper (Fig. 8): one conical beam element against 3D linear elasticity.

Greenhill, Bickford & Nelson (1985), Fig. 8 "Single beam element versus finite element
elasticity stiffness comparison": the ratio of the terms K11, K12, K22 of the free-end
2 x 2 stiffness of one conical element to a finite element elasticity solution, against
the cone angle. The cones are those of Example 2 (half-angle alpha of the wall to the
axis, normal wall thickness t = 1 cm, mean radius a0 = 2 cm at the fixed small end; the
axial length L is not in the OCR: a parameter, default 0.1 m). The end faces are planar
and normal to the axis, so the radii at axial x are a0 + x tan(alpha) -/+ t / (2 cos alpha).

Elasticity model (the definitions are prescribed, not the paper's, whose text is lost):

* 3D isotropic linear elasticity (E = 2.07e11 Pa, nu = 0.3: parameters), solved with
  scikit-fem on a structured mesh of triquadratic 27-node hexahedra (``ElementHex2``,
  isoparametric ``MeshHex2``: the circular arcs are quadratic), 3 x 3 x 3 Gauss points.
  The mesh is mapped from a box in (xi, theta, eta): x = L B(xi; 3, 2) (regularized
  incomplete beta: graded towards the clamped face, x ~ xi^3, and the loaded face),
  r = a0 + x tan(alpha) + eta t / cos(alpha) with eta graded towards both surfaces
  (the clamped face's outer corner, 90 + alpha degrees, carries the stress singularity
  that sets the mesh needs).
* A quarter model (y >= 0, z >= 0): bending in the x-y plane is symmetric about z = 0
  (u_z = 0 there) and antisymmetric about y = 0 (u_x = u_z = 0 there).
* Small-end face x = 0 fully fixed (u = 0). Free face x = L: load case F, a uniform
  shear traction t_y = F / A; load case M, the linear normal traction t_x = -M y / I
  (a moment M about +z), A and I = int y^2 dA of the (discretized) face. The work-
  conjugate generalized displacements are the face-mean deflection v = int u_y dA / A
  and the least-squares rotation Gamma = -int u_x y dA / I (u_x = -y Gamma for a plane
  section), so the flexibility f = G^T K^-1 G is symmetric (reciprocity) and its
  inverse is the stiffness of the (v, Gamma) pair.
* Mesh convergence: ``MeshSpec.levels`` meshes, the axial and radial element counts
  doubled from level to level (the circumferential count is fixed: its error is below
  2e-4, shown by the harmonic reference). Richardson extrapolation of each K term from
  the last three levels, K_inf = K_2 + (K_2 - K_1) / (2^p - 1), with the observed order
  p; the estimated error is |K_inf - K_2| (the finest level's error estimate, a
  conservative bound of the extrapolated value's).
* An independent reference, exact in theta: the n = 1 circumferential harmonic of the
  same 3D problem (u_x, u_r ~ cos theta, u_theta ~ sin theta; e.g. Zienkiewicz & Taylor,
  The Finite Element Method, vol. 1, "axisymmetric solids under non-symmetric load"),
  on a fine 9-node quadrilateral mesh of the (x, r) meridian section with the same
  grading (``harmonic_flexibility``).

Findings (L = 0.1 m, the report's meshes; ``tests/test_paper_elasticity.py`` checks the method):

* The tube (0 deg) is within 0.6 % of the element, i.e. of the Timoshenko cantilever:
  the full clamp's end effect, which falls as 1 / L. With the taper the element / solid
  ratios dip below 1 (K12 0.75 at 30 deg), then rise steeply (60 deg: K11 2.59, K12 1.89,
  K22 5.97): the face tractions normal to the axis act largely across the inclined wall,
  which bends locally, so the definitions of load and displacement matter at large
  angles; in flexibility the element's tip deflection is 3 % of the solid's at 60 deg.
* Richardson-extrapolated values agree with the harmonic reference within 3.4e-4 (the
  finest 3D level within 1.3e-3 at 60 deg, 4e-4 at 45 deg and below); observed orders
  2.0 (60 deg) to 2.9 (0 deg), the clamped outer corner's singularity limiting them.

Beam element (conegen.element): one conical element, Cone(ri, Ri, rj, Rj, L) with the
radii above at the ends, Material(E, G = E / 2 (1 + nu), rho, k) with Cowper's
hollow-circle shear factor at mid-length radii (as ``conegen.rotor.model.Segment``), Nelson's
8 DOFs (shear coordinates condensed, ``condense_shear=True``); clamped at the small end,
so the free-end stiffness is the (v_j, Gamma_j) block of KB + KS. Sign convention:
Gamma = rotation about Z = dv/ds without shear (DOF_NAMES), so for a cantilever
K12 < 0, as for the elasticity pair above (checked on the cylinder against Timoshenko's
closed form). V pairs with Gamma in the X-Y plane; the X-Z pair (w, B), B = -dw/ds, has
the same K11, K22 and the opposite K12 (v couples to no B).
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
import skfem
from scipy.spatial import cKDTree
from scipy.special import betainc
from threadpoolctl import threadpool_limits

from ..element import Cone, Material, element_matrices
from ..rotor.model import hollow_circle_shear_factor
from ..plots import new_figure, save_png
from ..files import write_atomic

__all__ = ["ANGLES_DEG", "DEFAULT_CACHE", "DEFAULT_LENGTH", "NU", "SOLVER_VERSION", "AngleConvergence",
           "ConeGeometry", "E", "ElasticityComparison", "LevelResult", "MeshSpec", "cache_key", "conclusions",
           "convergence_figure", "element_stiffness", "figure", "harmonic_flexibility", "richardson",
           "solid_flexibility", "study", "table_markdown"]

#: Bump when a change alters the computed numbers (it invalidates the cache).
SOLVER_VERSION = 1
ANGLES_DEG = (0.0, 15.0, 30.0, 45.0, 60.0)
DEFAULT_LENGTH = 0.1  # m (chosen, as in conegen.paper.stepped)
MEAN_RADIUS = 0.02  # m, mean radius at the fixed end (paper)
THICKNESS = 0.01  # m, wall thickness normal to the wall (paper)
E, NU = 2.07e11, 0.3  # Pa, - (chosen steel, as Example 2)
RHO = 7833.0  # kg/m^3: the Material needs one; it does not enter the stiffness
DEFAULT_CACHE = Path("build/cache/elasticity")
TERMS = ("K11", "K12", "K22")
_QUADRATURE = 5  # Gauss order: 3 points per direction, exact for the affine triquadratic stiffness
_AXIAL_GRADING = (3.0, 2.0)  # beta-map exponents at the clamped and loaded faces
_RADIAL_GRADING = 2.0  # eta-map exponent at both surfaces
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
    return betainc(*_AXIAL_GRADING, np.linspace(0.0, 1.0, n + 1))


def _radial_nodes(n: int) -> np.ndarray:
    e = np.linspace(-1.0, 1.0, n + 1)
    return 0.5 * np.sign(e) * (1.0 - (1.0 - np.abs(e)) ** _RADIAL_GRADING)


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
    basis = skfem.Basis(mesh, skfem.ElementHex2(), intorder=_QUADRATURE)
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
    fb = skfem.Basis(face, skfem.ElementQuad2(), intorder=_QUADRATURE)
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
    basis = skfem.Basis(mesh, skfem.ElementQuad2(), intorder=_QUADRATURE + 1)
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
    lb = skfem.Basis(line, skfem.ElementLineP2(), intorder=_QUADRATURE + 3)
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


def _terms(K: np.ndarray) -> tuple[float, float, float]:
    """(K11, K12, K22) of a 2 x 2 stiffness (K12 from the symmetric part)."""
    return float(K[0, 0]), float(0.5 * (K[0, 1] + K[1, 0])), float(K[1, 1])


# --------------------------------------------------------------------------- the beam element

def element_stiffness(geometry: ConeGeometry, young: float = E, nu: float = NU) -> np.ndarray:
    """One conical element clamped at the small end: the free-end (v_j, Gamma_j) stiffness (N/m, N, N m)."""
    ri, Ri = geometry.radii(0.0)
    rj, Rj = geometry.radii(geometry.length)
    r_mid, R_mid = geometry.radii(geometry.length / 2)
    k = hollow_circle_shear_factor(nu, r_mid / R_mid)
    m = element_matrices(Cone(ri, Ri, rj, Rj, geometry.length), Material(young, young / (2 * (1 + nu)), RHO, k),
                         names=("KB", "KS"), condense_shear=True)
    K = (m["KB"] + m["KS"])[0]
    j = [m.dofs.index("v_j"), m.dofs.index("Gamma_j")]
    return K[np.ix_(j, j)]


# --------------------------------------------------------------------------- convergence

def richardson(values: Sequence[float], ratio: float = 2.0) -> tuple[float, float, float]:
    """(extrapolated, observed order p, estimated error |K_inf - K_finest|) from the last three levels.

    p = log((q0 - q1) / (q1 - q2)) / log(ratio). Without monotone convergence (the
    changes do not shrink, or change sign) p is NaN, the finest value is returned and
    the error estimate is the last change (no extrapolation is justified).
    """
    q0, q1, q2 = (float(v) for v in values[-3:])
    d1, d2 = q0 - q1, q1 - q2
    if d2 == 0.0:
        return q2, math.nan, 0.0
    rho = d1 / d2
    if rho <= 1.0:
        return q2, math.nan, abs(d2)
    p = math.log(rho) / math.log(ratio)
    extrapolated = q2 - d2 / (ratio ** p - 1.0)
    return extrapolated, p, abs(extrapolated - q2)


@dataclass(frozen=True)
class AngleConvergence:
    """The mesh study of one cone: per level the counts, dofs, (K11, K12, K22), reciprocity and seconds;
    the Richardson limit, observed order and estimated relative error per term; the harmonic reference
    (K11, K12, K22) on ``HARMONIC_MESH`` and its error indicator, the relative change from half the counts."""

    angle_deg: float
    levels: tuple[tuple[int, int, int], ...]
    dofs: tuple[int, ...]
    K: tuple[tuple[float, float, float], ...]
    reciprocity: tuple[float, ...]
    seconds: tuple[float, ...]
    extrapolated: tuple[float, float, float]
    order: tuple[float, float, float]
    estimated_error: tuple[float, float, float]
    harmonic: tuple[float, float, float] | None
    harmonic_error: tuple[float, float, float] | None

    @property
    def relative_changes(self) -> tuple[tuple[float, float, float], ...]:
        """|K_k - K_(k-1)| / |K_k| per level k >= 1 and term."""
        K = np.array(self.K)
        return tuple(tuple(float(v) for v in row) for row in np.abs(np.diff(K, axis=0)) / np.abs(K[1:]))

    @property
    def harmonic_difference(self) -> tuple[float, float, float] | None:
        """(3D extrapolated - harmonic) / harmonic per term."""
        if self.harmonic is None:
            return None
        return tuple(float(a / b - 1.0) for a, b in zip(self.extrapolated, self.harmonic))

    def to_json(self) -> dict:
        data = asdict(self)
        data["relative_changes"] = self.relative_changes
        data["harmonic_difference"] = self.harmonic_difference
        return data


def _convergence(angle: float, levels: Sequence[LevelResult], harmonic: Sequence[LevelResult]) -> AngleConvergence:
    K = tuple(_terms(level.stiffness) for level in levels)
    fits = [richardson([k[i] for k in K]) for i in range(3)]
    extrapolated = tuple(fit[0] for fit in fits)
    href = herr = None
    if harmonic:
        coarse, fine = (_terms(h.stiffness) for h in harmonic)
        href = fine
        herr = tuple(abs(f / c - 1.0) for c, f in zip(coarse, fine))
    return AngleConvergence(
        angle_deg=angle, levels=tuple(level.counts for level in levels), dofs=tuple(level.dofs for level in levels),
        K=K, reciprocity=tuple(level.reciprocity for level in levels),
        seconds=tuple(level.seconds for level in levels), extrapolated=extrapolated,
        order=tuple(fit[1] for fit in fits),
        estimated_error=tuple(fit[2] / abs(x) for fit, x in zip(fits, extrapolated)),
        harmonic=href, harmonic_error=herr)


# --------------------------------------------------------------------------- cache

def _inputs(geometry: ConeGeometry, young: float, nu: float, mesh: MeshSpec, harmonic: tuple[int, int] | None) -> dict:
    return {"solver_version": SOLVER_VERSION, "scikit_fem": skfem.__version__, "element": "ElementHex2",
            "quadrature": _QUADRATURE, "grading": {"axial": list(_AXIAL_GRADING), "radial": _RADIAL_GRADING},
            "geometry": asdict(geometry), "material": {"E": float(young), "nu": float(nu)}, "mesh": asdict(mesh),
            "harmonic": None if harmonic is None else list(harmonic)}


def cache_key(geometry: ConeGeometry, young: float = E, nu: float = NU, mesh: MeshSpec = MeshSpec(),
              harmonic: tuple[int, int] | None = HARMONIC_MESH) -> str:
    """sha256 of every input of one cone's computation (geometry, material, meshes, solver, scikit-fem)."""
    text = json.dumps(_inputs(geometry, young, nu, mesh, harmonic), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _level_from_json(data: dict) -> LevelResult:
    return LevelResult(tuple(data["counts"]), int(data["dofs"]),
                       tuple(tuple(row) for row in data["flexibility"]), float(data["seconds"]))


def _solve_cone(geometry: ConeGeometry, young: float, nu: float, mesh: MeshSpec,
                harmonic: tuple[int, int] | None) -> tuple[list[LevelResult], list[LevelResult]]:
    levels = [solid_flexibility(geometry, young, nu, *mesh.level(k)) for k in range(mesh.levels)]
    references = [] if harmonic is None else [
        harmonic_flexibility(geometry, young, nu, harmonic[0] // 2, harmonic[1] // 2),
        harmonic_flexibility(geometry, young, nu, *harmonic)]
    return levels, references


def _cone(geometry: ConeGeometry, young: float, nu: float, mesh: MeshSpec, harmonic: tuple[int, int] | None,
          cache: Path | None, recompute: bool) -> tuple[list[LevelResult], list[LevelResult], bool]:
    """The levels and harmonic references of one cone, and whether they came from the cache."""
    key = cache_key(geometry, young, nu, mesh, harmonic)
    path = None if cache is None else Path(cache) / f"{key}.json"
    if path is not None and not recompute and path.exists():
        try:  # a damaged or foreign entry is a miss: solved again and overwritten
            data = json.loads(path.read_text(encoding="utf-8"))
            if data["key"] == key:
                return ([_level_from_json(d) for d in data["levels"]],
                        [_level_from_json(d) for d in data["harmonic"]], True)
        except (ValueError, KeyError, TypeError):
            pass
    levels, references = _solve_cone(geometry, young, nu, mesh, harmonic)
    if path is not None:
        write_atomic(path, json.dumps({"key": key, "inputs": _inputs(geometry, young, nu, mesh, harmonic),
                                        "levels": [asdict(v) for v in levels],
                                        "harmonic": [asdict(v) for v in references]}, indent=1).encode("utf-8"))
    return levels, references, False


# --------------------------------------------------------------------------- the study

@dataclass(frozen=True)
class ElasticityComparison:
    """Fig. 8 at one length: per angle the elasticity (Richardson-extrapolated) and element stiffness
    [[K11, K12], [K12, K22]] (N/m, N, N m), the ratios element / elasticity, the mesh studies."""

    length_m: float
    E: float
    nu: float
    mean_radius_m: float
    thickness_m: float
    angles_deg: tuple[float, ...]
    K_elasticity: tuple[tuple[tuple[float, float], tuple[float, float]], ...]
    K_element: tuple[tuple[tuple[float, float], tuple[float, float]], ...]
    K11_ratio: tuple[float, ...]
    K12_ratio: tuple[float, ...]
    K22_ratio: tuple[float, ...]
    convergence: tuple[AngleConvergence, ...]
    mesh: MeshSpec
    runtime_s: float
    from_cache: tuple[bool, ...]

    def ratio(self, term: str) -> tuple[float, ...]:
        return getattr(self, f"{term}_ratio")

    def to_json(self) -> dict:
        return {"length_m": self.length_m, "E": self.E, "nu": self.nu, "mean_radius_m": self.mean_radius_m,
                "thickness_m": self.thickness_m, "angles_deg": list(self.angles_deg),
                "K11_ratio": list(self.K11_ratio), "K12_ratio": list(self.K12_ratio),
                "K22_ratio": list(self.K22_ratio), "K_elasticity": _lists(self.K_elasticity),
                "K_element": _lists(self.K_element), "convergence": [c.to_json() for c in self.convergence],
                "mesh": asdict(self.mesh), "runtime_s": self.runtime_s, "from_cache": list(self.from_cache)}


def _lists(value):
    return [_lists(v) for v in value] if isinstance(value, (tuple, list)) else value


def _matrix(terms: Sequence[float]) -> tuple[tuple[float, float], tuple[float, float]]:
    return ((float(terms[0]), float(terms[1])), (float(terms[1]), float(terms[2])))


def study(length: float = DEFAULT_LENGTH, angles_deg: Sequence[float] = ANGLES_DEG, *, young: float = E,
          nu: float = NU, mesh: MeshSpec = MeshSpec(), harmonic: tuple[int, int] | None = HARMONIC_MESH,
          cache: Path | str | None = DEFAULT_CACHE, recompute: bool = False,
          progress: Callable[[str], None] | None = None) -> ElasticityComparison:
    """Fig. 8 at one length: every angle's mesh study (cached per cone as JSON by ``cache_key``; ``cache``
    None: no cache; ``recompute``: solve again and overwrite), the element, the ratios."""
    start = time.perf_counter()
    studies, elements, hits = [], [], []
    for angle in angles_deg:
        geometry = ConeGeometry(float(angle), float(length))
        levels, references, hit = _cone(geometry, young, nu, mesh, harmonic, None if cache is None else Path(cache),
                                        recompute)
        studies.append(_convergence(float(angle), levels, references))
        elements.append(_terms(element_stiffness(geometry, young, nu)))
        hits.append(hit)
        if progress is not None:
            c = studies[-1]
            progress(f"L = {length:g} m, {angle:g} deg: {'cached' if hit else f'{sum(c.seconds):.1f} s'}, "
                     f"{c.dofs[-1]} dofs, est. error {max(c.estimated_error):.1e}")
    ratios = np.array(elements) / np.array([c.extrapolated for c in studies])
    return ElasticityComparison(
        length_m=float(length), E=float(young), nu=float(nu), mean_radius_m=MEAN_RADIUS, thickness_m=THICKNESS,
        angles_deg=tuple(float(a) for a in angles_deg),
        K_elasticity=tuple(_matrix(c.extrapolated) for c in studies), K_element=tuple(_matrix(e) for e in elements),
        K11_ratio=tuple(float(v) for v in ratios[:, 0]), K12_ratio=tuple(float(v) for v in ratios[:, 1]),
        K22_ratio=tuple(float(v) for v in ratios[:, 2]), convergence=tuple(studies), mesh=mesh,
        runtime_s=time.perf_counter() - start, from_cache=tuple(hits))


# --------------------------------------------------------------------------- table, conclusions, figures

def table_markdown(result: ElasticityComparison) -> str:
    """Per angle: the element / elasticity ratios, the elasticity terms, finest dofs and error estimates."""
    lines = [("| angle (deg) | K11 ratio | K12 ratio | K22 ratio | K11 elast. (N/m) | K12 elast. (N) | "
              "K22 elast. (N m) | dofs (finest) | est. error | vs harmonic |"),
             "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for i, c in enumerate(result.convergence):
        K = c.extrapolated
        diff = "n/a" if c.harmonic_difference is None else f"{max(abs(d) for d in c.harmonic_difference):.1e}"
        lines.append(f"| {c.angle_deg:g} | {result.K11_ratio[i]:.4f} | {result.K12_ratio[i]:.4f} | "
                     f"{result.K22_ratio[i]:.4f} | {K[0]:.5e} | {K[1]:.5e} | {K[2]:.5e} | {c.dofs[-1]} | "
                     f"{max(c.estimated_error):.1e} | {diff} |")
    return "\n".join(lines)


def conclusions(results: Sequence[ElasticityComparison]) -> str:
    """What the numbers say, stated from them (for the report)."""
    parts = []
    for r in results:
        worst = max(max(c.estimated_error) for c in r.convergence)
        spans = []
        for term in TERMS:
            values = r.ratio(term)
            low, high = int(np.argmin(values)), int(np.argmax(values))
            spans.append(f"{term} {values[low]:.3f} ({r.angles_deg[low]:g} deg) to {values[high]:.3f} "
                         f"({r.angles_deg[high]:g} deg)")
        harmonic = [max(abs(d) for d in c.harmonic_difference) for c in r.convergence if c.harmonic is not None]
        check = (f"; the 3D limits agree with the exact-in-theta harmonic solution within {max(harmonic):.1e}"
                 if harmonic else "")
        parts.append(f"At L = {r.length_m:g} m the element / elasticity ratios span {', '.join(spans)} "
                     f"(elasticity Richardson-extrapolated, estimated error at most {worst:.1e}{check}).")
    for r in results:
        if 0.0 in r.angles_deg:
            i = r.angles_deg.index(0.0)
            parts.append(
                f"At 0 deg and L = {r.length_m:g} m (a tube; the element is then the exact Timoshenko "
                f"cantilever) the ratios are {r.K11_ratio[i]:.4f}, {r.K12_ratio[i]:.4f}, {r.K22_ratio[i]:.4f}: "
                "the fully fixed face also stops the section's warping and Poisson contraction, an end effect "
                "that falls as 1/L, and Cowper's shear factor is an approximation.")
    last = results[0]
    alpha = last.angles_deg[-1]
    f_element, f_solid = (np.linalg.inv(np.array(K[-1])) for K in (last.K_element, last.K_elasticity))
    parts.append(
        f"At {alpha:g} deg the cone is a flaring shell rather than a beam, and the loads on the face normal to "
        f"the axis act largely across the inclined wall (a fraction sin(alpha) = {math.sin(math.radians(alpha)):.2f} "
        "of the moment's axial traction is normal to the wall), which bends locally; the beam's sections stay "
        f"plane and rigid. So K22 of the element is {last.K22_ratio[-1]:.2f} times the solid's, and in "
        f"flexibility the gap is wider: the element's tip deflection under a force is "
        f"{f_element[0, 0] / f_solid[0, 0]:.3f} of the solid's (the 2 x 2 stiffness is nearly singular, "
        "K12^2 close to K11 K22, so its terms alone understate the difference).")
    return " ".join(parts)


_MARKERS = {"K11": "*", "K12": "o", "K22": "+"}


def figure(result: ElasticityComparison, path) -> Path:
    """Fig. 8: element / elasticity stiffness ratio of K11, K12, K22 against the cone angle (PNG)."""
    fig = new_figure(figsize=(6.0, 4.5))
    ax = fig.add_subplot()
    for term in TERMS:
        ax.plot(result.angles_deg, result.ratio(term), color="black", marker=_MARKERS[term], markersize=8,
                markerfacecolor="none" if term == "K12" else "black", linewidth=1.0, label=term)
    ax.set_xlim(0.0, 75.0)
    ax.set_xticks([0, 15, 30, 45, 60, 75])
    ax.set_xlabel("CONE ANGLE, DEGREES")
    ax.set_ylabel("STIFFNESS RATIO")
    ax.legend(title="TERM", frameon=False)
    ax.set_title(f"Single beam element / 3D elasticity, L = {result.length_m:g} m", fontsize=10)
    return save_png(fig, path)


def convergence_figure(result: ElasticityComparison, path) -> Path:
    """|K_level - K_inf| / |K_inf| against dofs, per term and angle (log-log), with the harmonic reference."""
    from matplotlib.ticker import NullFormatter

    fig = new_figure(figsize=(11.0, 3.8))
    axes = fig.subplots(1, 3, sharey=True)
    for i, (ax, term) in enumerate(zip(axes, TERMS)):
        for c in result.convergence:
            errors = [abs(K[i] / c.extrapolated[i] - 1.0) for K in c.K]
            line, = ax.loglog(c.dofs, errors, marker="o", label=f"{c.angle_deg:g} deg")
            if c.harmonic is not None:
                ax.axhline(max(abs(c.harmonic[i] / c.extrapolated[i] - 1.0), 1e-9), color=line.get_color(),
                           linestyle=":", linewidth=0.8)
        ax.set_title(term)
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("dofs (quarter model)")
        ax.grid(True, which="both", linewidth=0.3)
    axes[0].set_ylabel("|K - K_extrapolated| / K_extrapolated")
    axes[0].legend(fontsize=8)
    fig.suptitle(f"Mesh convergence, L = {result.length_m:g} m (dotted: |harmonic - extrapolated|)", fontsize=10)
    fig.tight_layout()
    return save_png(fig, path)
