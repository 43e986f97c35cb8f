"""Example 2 of the paper: stepped cylinders versus one conical element (Figs 4-7, 9, 10; Table 2).

Greenhill, Bickford & Nelson (1985), Numerical Examples: cantilevered cones, fixed at
the small end, of half-angle 0, 15, 30, 45 and 60 deg, normal wall thickness 1.0 cm and
mean radius 2.0 cm at the fixed end, are modelled (a) by one conical element and (b) by
a stepped cylinder of n = 1..8 equal-length subelements (Fig. 4). Figs 5-7 plot the
ratios Ksc/Kc of the three terms of the 2 x 2 free-end stiffness (K11 translational,
K12 translational-rotational, K22 rotational), Figs 9-10 the ratios of the first and
second natural frequencies.

What the surviving OCR does not give, and is chosen here (a reconstruction, not the
paper's data):

* Table 2 (the cones' properties) is missing and the axial length is not stated: the
  radial wall thickness is t / cos(alpha), the mean radius a0 + x tan(alpha), the
  radii mean -/+ t / (2 cos alpha) (``cone_table``). Default length 0.1 m (2 outer
  diameters of the 0-deg cone: beam-like at the fixed end), with 0.02, 0.05 and 0.2 m
  to show what depends on it.
* Steel: E = 2.07e11 Pa, nu = 0.3 (G = E / 2.6), rho = 7833 kg/m^3; the shear factor
  is Cowper's hollow-circle one (``conegen.rotor.model.hollow_circle_shear_factor``) at each
  element's mid-length radii (a cylinder: its own radii), as ``conegen.rotor.model.Segment``.
* Radius rule of the cylinders: ``"midpoint"`` (the cone's inner and outer radii at the
  subelement's axial midpoint, the usual rule of rotor programs), or the alternative
  ``"mean_section"`` (the cylinder with the subelement's mean area and mean I).
* "Single/one element stepped cylinder" (the captions of Figs 5-7, 9, 10): the n
  cylinders form one element whose interior nodes are statically (Guyan) condensed
  onto the free end: exact for the stiffness, the consistent Guyan reduction for the
  mass. Both models then have 2 DOFs per bending plane, so f1, f2 compare like with
  like, and at 0 deg the two coincide exactly (the conical element holds the exact
  static solution of a uniform Timoshenko beam). The ratios with every node kept
  (n cylinder elements against n conical elements on the same nodes) are given too.

Elements are Nelson's 8-DOF form (shear coordinates statically condensed per element,
``condense_shear=True``; the 12-DOF form gives the same free-end stiffness); the small
end is clamped (v, w, B, Gamma; its shear strain V / (k G A) stays free). At zero speed
the bending planes decouple; the XY plane (v, Gamma) is used.

Findings (measured; ``tests/test_paper_stepped.py``):

* The cubic conical element is exact only at zero taper. Otherwise its free-end
  stiffness is a Ritz upper bound of the exact beam's (``exact_free_end_stiffness``:
  the unit-load flexibility of the tapered Timoshenko cantilever by quadrature), at
  0.1 m and 60 deg K11 +11.8 %, K12 -11.8 %, K22 +95 % (same constant k); m conical
  elements converge as m^-4.
* The stepped cylinders converge to the exact beam (with local k) as n^-2 (midpoint
  rule; the mean-section rule alike), so Ksc/Kc tends to Kexact/Kc, not to 1: at 0.1 m
  and 60 deg, n = 8 gives K11 0.959, K12 1.180, K22 0.556. Only for short or slightly
  tapered cones (0.02 m: within 10 % at n = 8) does Ksc/Kc approach 1.
* The one conical element's f1 is 2.6 % (0 deg) to 86 % (60 deg) above the converged
  cone's at 0.1 m: the one-element frequency ratios compare two 2-DOF models.
"""

from __future__ import annotations

import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.linalg
from scipy.integrate import quad
from threadpoolctl import threadpool_limits

from ..element import Cone, Material, element_matrices
from ..rotor.model import hollow_circle_shear_factor
from ..plots import new_figure, save_png

__all__ = ["ANGLES_DEG", "DEFAULT_LENGTH", "LENGTHS", "NU", "RHO", "RULES", "SUBELEMENTS", "ConeRow", "E", "G",
           "SteppedResult", "cone_radii", "cone_table", "cylinder_radii", "exact_free_end_stiffness", "free_end",
           "plot_figures", "plot_lengths", "plot_term", "shear_factor", "stepped_comparison", "stepped_lengths",
           "table_markdown"]

ANGLES_DEG = (0.0, 15.0, 30.0, 45.0, 60.0)
SUBELEMENTS = tuple(range(1, 9))
NORMAL_THICKNESS = 0.01  # m, the paper's 1.0 cm normal to the wall
FIXED_MEAN_RADIUS = 0.02  # m, the paper's 2.0 cm at the fixed (small) end
DEFAULT_LENGTH = 0.1  # m, chosen (not in the OCR)
LENGTHS = (0.02, 0.05, 0.1, 0.2)  # m, chosen
E, NU, RHO = 2.07e11, 0.3, 7833.0  # chosen steel
G = E / (2.0 * (1.0 + NU))
#: Elements of the converged cone (frequency reference): f1, f2 within 1e-4 of 128 elements (2e-4 at 0.2 m).
CONVERGED_ELEMENTS = 64
RULES = {
    "midpoint": "each cylinder has the cone's inner and outer radii at the subelement's axial midpoint",
    "mean_section": "each cylinder has the subelement's mean area and mean area moment of inertia",
}
TERMS = ("K11", "K12", "K22", "f1", "f2")
_PLANE = [0, 3, 4, 7]  # v_i, Gamma_i, v_j, Gamma_j of Nelson's 8 DOFs (XY plane)
_MARKERS = ("s", "o", "^", "+", "x")


# --------------------------------------------------------------------------- geometry (Table 2)

def cone_radii(angle_deg: float, x) -> tuple[np.ndarray, np.ndarray]:
    """Inner and outer radii (m) at axial distance x (m) from the fixed end (Table 2 reconstruction)."""
    alpha = math.radians(angle_deg)
    mean = FIXED_MEAN_RADIUS + np.asarray(x, dtype=float) * math.tan(alpha)
    half = NORMAL_THICKNESS / (2.0 * math.cos(alpha))
    return mean - half, mean + half


def _area(r, R):
    return np.pi * (np.square(R) - np.square(r))


def _inertia(r, R):
    return np.pi / 4.0 * (np.power(R, 4) - np.power(r, 4))


@dataclass(frozen=True)
class ConeRow:
    """One cone of the reconstructed Table 2 (SI units; fixed = small end, free = large end)."""

    angle_deg: float
    length_m: float
    radial_thickness: float
    ri_fixed: float
    ro_fixed: float
    ri_free: float
    ro_free: float
    area_fixed: float
    area_free: float
    inertia_fixed: float
    inertia_free: float


def cone_table(length: float = DEFAULT_LENGTH, angles_deg=ANGLES_DEG) -> tuple[ConeRow, ...]:
    """The Table-2-like list of the cones (a reconstruction: the paper's Table 2 is not in the OCR)."""
    rows = []
    for angle in angles_deg:
        (ri, ri_free), (ro, ro_free) = cone_radii(angle, [0.0, length])
        rows.append(ConeRow(float(angle), float(length), NORMAL_THICKNESS / math.cos(math.radians(angle)),
                            float(ri), float(ro), float(ri_free), float(ro_free),
                            float(_area(ri, ro)), float(_area(ri_free, ro_free)),
                            float(_inertia(ri, ro)), float(_inertia(ri_free, ro_free))))
    return tuple(rows)


def table_markdown(length: float = DEFAULT_LENGTH, angles_deg=ANGLES_DEG) -> str:
    """``cone_table`` as a Markdown table (cm, cm^2, cm^4), titled as a reconstruction of Table 2."""
    head = ("| angle (deg) | L (cm) | radial t (cm) | r fixed (cm) | R fixed (cm) | r free (cm) | R free (cm) "
            "| A fixed (cm^2) | A free (cm^2) | I fixed (cm^4) | I free (cm^4) |")
    lines = [f"Table 2 (reconstructed; E = {E:.3g} Pa, nu = {NU}, rho = {RHO:g} kg/m^3)", "", head,
             "|" + "---|" * 11]
    for row in cone_table(length, angles_deg):
        lines.append(f"| {row.angle_deg:g} | {100 * row.length_m:.4g} | {100 * row.radial_thickness:.4f} "
                     f"| {100 * row.ri_fixed:.4f} | {100 * row.ro_fixed:.4f} | {100 * row.ri_free:.4f} "
                     f"| {100 * row.ro_free:.4f} | {1e4 * row.area_fixed:.4f} | {1e4 * row.area_free:.4f} "
                     f"| {1e8 * row.inertia_fixed:.4f} | {1e8 * row.inertia_free:.4f} |")
    return "\n".join(lines) + "\n"


def shear_factor(r, R) -> np.ndarray:
    """Cowper's hollow-circle shear factor at radii (r, R), nu = ``NU``."""
    return np.asarray(hollow_circle_shear_factor(NU, np.asarray(r) / np.asarray(R)), dtype=float)


def cylinder_radii(angle_deg: float, length: float, n: int, rule: str = "midpoint") -> tuple[np.ndarray, np.ndarray]:
    """Inner and outer radii of the n stepped cylinders (Fig. 4) by ``rule`` (see ``RULES``)."""
    if rule not in RULES:
        raise ValueError(f"rule: expected one of {sorted(RULES)}, got {rule!r}")
    h = length / n
    start = np.arange(n) * h
    if rule == "midpoint":
        return cone_radii(angle_deg, start + h / 2)
    nodes, weights = np.polynomial.legendre.leggauss(3)  # exact for I(x), degree 4
    x = start[:, None] + h / 2 * (1.0 + nodes)
    r, R = cone_radii(angle_deg, x)
    area = _area(r, R) @ weights / 2
    inertia = _inertia(r, R) @ weights / 2
    sum_squares, difference = 4.0 * inertia / area, area / np.pi  # R^2 + r^2, R^2 - r^2
    return np.sqrt((sum_squares - difference) / 2), np.sqrt((sum_squares + difference) / 2)


# --------------------------------------------------------------------------- element models

def _plane_matrices(cones: Cone, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per element (N, 4, 4) stiffness KB + KS and mass MT + MR on (v_i, Gamma_i, v_j, Gamma_j)."""
    m = element_matrices(cones, Material(E, G, RHO, k), condense_shear=True, names=("MT", "MR", "KB", "KS"))
    pick = np.ix_(range(cones.n), _PLANE, _PLANE)
    return (m["KB"] + m["KS"])[pick], (m["MT"] + m["MR"])[pick]


def _cantilever(K: np.ndarray, M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A chain of elements (n, 4, 4) in one plane, clamped at node 0: (2n, 2n) stiffness and mass."""
    n = K.shape[0]
    KK, MM = np.zeros((2 * n + 2, 2 * n + 2)), np.zeros((2 * n + 2, 2 * n + 2))
    for e in range(n):
        block = slice(2 * e, 2 * e + 4)
        KK[block, block] += K[e]
        MM[block, block] += M[e]
    return KK[2:, 2:], MM[2:, 2:]


def free_end(K: np.ndarray, M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Clamped chain (n, 4, 4) -> 2 x 2 free-end (v, Gamma) stiffness and Guyan-reduced mass."""
    KK, MM = _cantilever(K, M)
    inner, end = slice(0, KK.shape[0] - 2), slice(KK.shape[0] - 2, None)
    T = np.vstack([-np.linalg.solve(KK[inner, inner], KK[inner, end]), np.eye(2)])
    return T.T @ KK @ T, T.T @ MM @ T


def _frequencies(K: np.ndarray, M: np.ndarray, count: int = 2) -> np.ndarray:
    """The lowest ``count`` natural frequencies (Hz) of K x = w^2 M x."""
    w2 = scipy.linalg.eigh(K, M, eigvals_only=True, subset_by_index=[0, count - 1])
    return np.sqrt(w2) / (2.0 * math.pi)


def _cone_elements(angle_deg: float, length: float, m: int) -> tuple[Cone, np.ndarray]:
    """The cone as m equal conical elements, shear factor at each element's mid-length."""
    r, R = cone_radii(angle_deg, np.linspace(0.0, length, m + 1))
    rm, Rm = cone_radii(angle_deg, (np.arange(m) + 0.5) * length / m)
    return Cone(r[:-1], R[:-1], r[1:], R[1:], length / m), shear_factor(rm, Rm)


def _cylinders(angle_deg: float, length: float, n: int, rule: str) -> tuple[Cone, np.ndarray]:
    r, R = cylinder_radii(angle_deg, length, n, rule)
    return Cone.cylinder(r, R, length / n), shear_factor(r, R)


def exact_free_end_stiffness(angle_deg: float, length: float, *, shear: str = "local") -> np.ndarray:
    """2 x 2 free-end stiffness of the tapered Timoshenko cantilever (v, Gamma), by the unit-load method.

    Flexibilities by quadrature (scipy ``quad``, relative tolerance 1e-12), x from the fixed end:
    f11 = int (L-x)^2/EI + int 1/(k G A), f12 = int (L-x)/EI, f22 = int 1/EI; K = F^-1. ``shear``:
    "local" (Cowper's k at each section: what the stepped cylinders and many conical elements
    converge to) or "constant" (k at mid-length: the one conical element's problem).
    """
    if shear not in ("local", "constant"):
        raise ValueError(f"shear: expected 'local' or 'constant', got {shear!r}")
    k_mid = shear_factor(*cone_radii(angle_deg, length / 2))

    def EI(x: float) -> float:
        return E * _inertia(*cone_radii(angle_deg, x))

    def kGA(x: float) -> float:
        r, R = cone_radii(angle_deg, x)
        return (shear_factor(r, R) if shear == "local" else k_mid) * G * _area(r, R)

    def integral(f) -> float:
        return quad(f, 0.0, length, epsabs=0.0, epsrel=1e-12, limit=200)[0]

    f11 = integral(lambda x: (length - x) ** 2 / EI(x)) + integral(lambda x: 1.0 / kGA(x))
    f12 = integral(lambda x: (length - x) / EI(x))
    f22 = integral(lambda x: 1.0 / EI(x))
    return np.linalg.inv(np.array([[f11, f12], [f12, f22]]))


# --------------------------------------------------------------------------- the comparison

def _stiffness_terms(K: np.ndarray) -> np.ndarray:
    """2 x 2 free-end stiffness -> K11, K12, K22."""
    return np.array([K[0, 0], K[0, 1], K[1, 1]])


def _terms(K: np.ndarray, f: np.ndarray) -> np.ndarray:
    """2 x 2 stiffness and (f1, f2) -> K11, K12, K22, f1, f2."""
    return np.concatenate([_stiffness_terms(K), f])


@dataclass(frozen=True, eq=False)
class SteppedResult:
    """Example 2 at one length and radius rule (arrays read-only; ``angles_deg`` x ``subelements``).

    ``stepped`` (A, n, 5): K11, K12, K22 (N/m, N, N m) and f1, f2 (Hz) of the one-element
    stepped cylinder (interior nodes condensed); ``cone`` (A, 5): one conical element;
    ``exact`` (A, 5): the quadrature stiffness and the converged cone's frequencies;
    ``exact_constant_k`` (A, 3): the quadrature stiffness with the one conical element's
    constant shear factor; ``stepped_nodes`` / ``cone_nodes`` (A, n, 2): f1, f2 of n
    cylinder / n conical elements with every node kept.
    """

    length_m: float
    rule: str
    angles_deg: tuple[float, ...]
    subelements: tuple[int, ...]
    stepped: np.ndarray
    cone: np.ndarray
    exact: np.ndarray
    exact_constant_k: np.ndarray
    stepped_nodes: np.ndarray
    cone_nodes: np.ndarray

    def ratio(self, term: str) -> np.ndarray:
        """Stepped over cone, (A, n), for a term of ``TERMS`` (Figs 5-7, 9, 10)."""
        return self.stepped[..., TERMS.index(term)] / self.cone[:, None, TERMS.index(term)]

    def exact_ratio(self, term: str) -> np.ndarray:
        """Stepped over exact, (A, n): for K terms the stepped cylinders' own error (for f1, f2 it
        also holds the one-element, 2-DOF, reduction's)."""
        return self.stepped[..., TERMS.index(term)] / self.exact[:, None, TERMS.index(term)]

    def cone_over_exact(self, term: str, shear: str = "local") -> np.ndarray:
        """One conical element over exact, (A,): the limit of ``ratio`` is 1 / this (local k).

        ``shear="constant"`` (K terms only): against the exact beam with the element's own
        constant k, so that only the element's cubic shape functions make the difference.
        """
        if shear not in ("local", "constant"):
            raise ValueError(f"shear: expected 'local' or 'constant', got {shear!r}")
        if shear == "constant":
            return self.cone[:, TERMS.index(term)] / self.exact_constant_k[:, TERMS.index(term)]
        return self.cone[:, TERMS.index(term)] / self.exact[:, TERMS.index(term)]

    def nodes_ratio(self, mode: int) -> np.ndarray:
        """f of n cylinder elements over f of n conical elements (all nodes kept), mode 1 or 2, (A, n)."""
        return self.stepped_nodes[..., mode - 1] / self.cone_nodes[..., mode - 1]

    def to_json(self) -> str:
        """The figures' data, the reconstructed Table 2 and the choices, as JSON text."""
        def rows(a: np.ndarray) -> list:
            return np.round(a, 12).tolist()

        data = {
            "length_m": self.length_m,
            "angles_deg": list(self.angles_deg),
            "subelements": list(self.subelements),
            **{f"{term}_ratio": rows(self.ratio(term)) for term in TERMS},
            "cone_table": [vars(row) for row in cone_table(self.length_m, self.angles_deg)],
            "radius_rule": f"{self.rule}: {RULES[self.rule]}",
            "stepped_model": "one element: the n cylinders' interior nodes statically (Guyan) condensed",
            "material": {"E": E, "nu": NU, "G": G, "rho": RHO,
                         "shear_factor": "Cowper hollow circle at each element's mid-length radii"},
            **{f"{term}_stepped_over_exact": rows(self.exact_ratio(term)) for term in TERMS[:3]},
            "cone_over_exact": {term: rows(self.cone_over_exact(term)) for term in TERMS},
            "cone_over_exact_constant_k": {term: rows(self.cone_over_exact(term, "constant")) for term in TERMS[:3]},
            "f1_ratio_nodes": rows(self.nodes_ratio(1)),
            "f2_ratio_nodes": rows(self.nodes_ratio(2)),
            "cone_hz": rows(self.cone[:, 3:]),
            "exact_hz": rows(self.exact[:, 3:]),
            "exact": "stiffness: unit-load quadrature (local Cowper k, or the element's constant k); "
                     f"frequencies: {CONVERGED_ELEMENTS} conical elements",
            "reconstruction": "Table 2, the length, material and radius rule are choices, not the paper's data",
        }
        return json.dumps(data, indent=2)


def _readonly(values: list) -> np.ndarray:
    array = np.array(values)
    array.setflags(write=False)
    return array


def _batch(models: list[tuple[Cone, np.ndarray]]) -> list[tuple[np.ndarray, np.ndarray]]:
    """``_plane_matrices`` of several chains in one kernel call, split back per chain."""
    cones = Cone(*(np.concatenate([getattr(c, key) for c, _ in models]) for key in ("ri", "Ri", "rj", "Rj", "length")))
    K, M = _plane_matrices(cones, np.concatenate([k for _, k in models]))
    bounds = np.cumsum([0] + [c.n for c, _ in models])
    return [(K[a:b], M[a:b]) for a, b in itertools.pairwise(bounds)]


def _reduced(K: np.ndarray, M: np.ndarray) -> np.ndarray:
    """K11, K12, K22, f1, f2 of a clamped chain condensed onto its free end."""
    K2, M2 = free_end(K, M)
    return _terms(K2, _frequencies(K2, M2))


def stepped_comparison(length: float = DEFAULT_LENGTH, rule: str = "midpoint",
                       angles_deg=ANGLES_DEG, subelements=SUBELEMENTS) -> SteppedResult:
    """Example 2 at one length (m): one conical element against n stepped cylinders, per angle."""
    if not length > 0:
        raise ValueError(f"length: must be > 0 ({length!r})")
    n_values = tuple(int(n) for n in subelements)
    stepped, cone, exact, constant_k, stepped_nodes, cone_nodes = [], [], [], [], [], []
    with threadpool_limits(limits=1, user_api="blas"):  # small dense problems: threads only cost
        for angle in angles_deg:
            chains = _batch([_cylinders(angle, length, n, rule) for n in n_values]
                            + [_cone_elements(angle, length, n) for n in n_values]
                            + [_cone_elements(angle, length, 1), _cone_elements(angle, length, CONVERGED_ELEMENTS)])
            cylinders, cones = chains[:len(n_values)], chains[len(n_values):2 * len(n_values)]
            stepped.append([_reduced(*c) for c in cylinders])
            stepped_nodes.append([_frequencies(*_cantilever(*c)) for c in cylinders])
            cone_nodes.append([_frequencies(*_cantilever(*c)) for c in cones])
            cone.append(_reduced(*chains[-2]))
            exact.append(_terms(exact_free_end_stiffness(angle, length), _frequencies(*_cantilever(*chains[-1]))))
            constant_k.append(_stiffness_terms(exact_free_end_stiffness(angle, length, shear="constant")))
    return SteppedResult(float(length), rule, tuple(float(a) for a in angles_deg), n_values,
                         *map(_readonly, (stepped, cone, exact, constant_k, stepped_nodes, cone_nodes)))


def stepped_lengths(lengths=LENGTHS, rule: str = "midpoint") -> tuple[SteppedResult, ...]:
    """``stepped_comparison`` for several lengths (m): how the conclusions depend on L."""
    return tuple(stepped_comparison(length, rule) for length in lengths)


# --------------------------------------------------------------------------- figures

_FIGURES = {"K11": ("5", "STIFFNESS RATIO, Ksc/Kc", "stiffness comparison, term K11"),
            "K12": ("6", "STIFFNESS RATIO, Ksc/Kc", "stiffness comparison, term K12"),
            "K22": ("7", "STIFFNESS RATIO, Ksc/Kc", "stiffness comparison, term K22"),
            "f1": ("9", "FREQUENCY RATIO, fsc/fc", "frequency comparison, first mode"),
            "f2": ("10", "FREQUENCY RATIO, fsc/fc", "frequency comparison, second mode")}


def _draw(axes, result: SteppedResult, term: str) -> None:
    ratio = result.ratio(term)
    for marker, angle, row in zip(_MARKERS, result.angles_deg, ratio):
        axes.plot(result.subelements, row, color="black", linewidth=0.9, marker=marker, fillstyle="none",
                  markersize=6, label=f"- {angle:g} DEG")
    axes.axhline(1.0, color="black", linewidth=0.4, linestyle=":")
    axes.set_xlabel("NUMBER OF SUBELEMENTS")
    axes.set_ylabel(_FIGURES[term][1])
    axes.xaxis.set_major_formatter("{x:.2f}")
    axes.yaxis.set_major_formatter("{x:.2f}")
    axes.tick_params(direction="in")


def plot_term(result: SteppedResult, term: str, path) -> Path:
    """One of Figs 5, 6, 7, 9, 10 (``term`` K11, K12, K22, f1, f2) as a PNG, in the paper's style."""
    if term not in _FIGURES:
        raise ValueError(f"term: expected one of {TERMS}, got {term!r}")
    number, _, title = _FIGURES[term]
    figure = new_figure(figsize=(5.5, 4.5))
    axes = figure.add_subplot()
    _draw(axes, result, term)
    axes.legend(title="CONE ANGLE", frameon=False, handlelength=1.0, fontsize=8)
    axes.set_title(f"Fig. {number} (reconstructed, L = {100 * result.length_m:g} cm): {title}", fontsize=9)
    figure.tight_layout()
    return save_png(figure, path)


def plot_figures(result: SteppedResult, directory) -> tuple[Path, ...]:
    """Figs 5, 6, 7, 9, 10 for one result, written as ``fig<N>_<term>.png`` into ``directory``."""
    return tuple(plot_term(result, term, Path(directory) / f"fig{_FIGURES[term][0]}_{term}.png") for term in TERMS)


def plot_lengths(results, path) -> Path:
    """A panel: one row per term (Figs 5, 6, 7, 9, 10), one column per length."""
    results = tuple(results)
    figure = new_figure(figsize=(3.2 * len(results), 2.6 * len(TERMS)))
    grid = figure.subplots(len(TERMS), len(results), squeeze=False)
    for column, result in enumerate(results):
        for row, term in enumerate(TERMS):
            axes = grid[row, column]
            _draw(axes, result, term)
            axes.set_title(f"Fig. {_FIGURES[term][0]} ({term}), L = {100 * result.length_m:g} cm", fontsize=8)
    grid[0, 0].legend(frameon=False, handlelength=1.0, fontsize=7)
    figure.tight_layout()
    return save_png(figure, path)
