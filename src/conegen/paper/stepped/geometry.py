"""The cones of Example 2 (the reconstructed Table 2) and the stepped cylinders that stand for them (Fig. 4)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...rotor.model import hollow_circle_shear_factor

ANGLES_DEG = (0.0, 15.0, 30.0, 45.0, 60.0)
SUBELEMENTS = tuple(range(1, 9))
NORMAL_THICKNESS = 0.01  # m, the paper's 1.0 cm normal to the wall
FIXED_MEAN_RADIUS = 0.02  # m, the paper's 2.0 cm at the fixed (small) end
DEFAULT_LENGTH = 0.1  # m, chosen (not in the OCR)
LENGTHS = (0.02, 0.05, 0.1, 0.2)  # m, chosen
E, NU, RHO = 2.07e11, 0.3, 7833.0  # chosen steel
G = E / (2.0 * (1.0 + NU))
RULES = {
    "midpoint": "each cylinder has the cone's inner and outer radii at the subelement's axial midpoint",
    "mean_section": "each cylinder has the subelement's mean area and mean area moment of inertia",
}


def cone_radii(angle_deg: float, x) -> tuple[np.ndarray, np.ndarray]:
    """Inner and outer radii (m) at axial distance x (m) from the fixed end (Table 2 reconstruction)."""
    alpha = math.radians(angle_deg)
    mean = FIXED_MEAN_RADIUS + np.asarray(x, dtype=float) * math.tan(alpha)
    half = NORMAL_THICKNESS / (2.0 * math.cos(alpha))
    return mean - half, mean + half


def annulus_area(r, R):
    return np.pi * (np.square(R) - np.square(r))


def annulus_inertia(r, R):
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
                            float(annulus_area(ri, ro)), float(annulus_area(ri_free, ro_free)),
                            float(annulus_inertia(ri, ro)), float(annulus_inertia(ri_free, ro_free))))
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
    area = annulus_area(r, R) @ weights / 2
    inertia = annulus_inertia(r, R) @ weights / 2
    sum_squares, difference = 4.0 * inertia / area, area / np.pi  # R^2 + r^2, R^2 - r^2
    return np.sqrt((sum_squares - difference) / 2), np.sqrt((sum_squares + difference) / 2)

