"""Range of double precision, checked before the kernels run.

Every entry of an element matrix is a product of powers of a few magnitudes
(length, section area and inertia, material constants, load, eccentricity) times
integer coefficients and a factorial denominator (the coefficient tables). The
check bounds the log10 of every such product, and of each intermediate the
kernels form, over a batch; only when a bound leaves the window does it look at
each element, and it then names the element, the input that drives the
magnitude out, and whether the matrix would overflow or underflow.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .coefficients import load_tables
from .validate import InvalidValue

#: Log10 magnitude factors of one element: length, section area and inertia
#: scales (largest end), squared radius scale, and the material and load inputs.
#: A matrix's own factors are ``load_tables()[name].magnitude_factors`` (generated).
_FACTORS = ("l", "area", "inertia", "radius2", "rho", "E", "Gk", "P", "e")
#: |log10| beyond which a magnitude is out of range: double precision spans
#: 1e-308..1e308, less ~1e7 for the integer coefficients and factorial denominators
#: and a further margin for sums of terms.
_LOG10_LIMIT = 290.0


@lru_cache(maxsize=None)
def _range_checks(names: tuple[str, ...]) -> tuple[np.ndarray, tuple[str, ...], np.ndarray]:
    """Exponent rows over ``_FACTORS`` of every magnitude the kernels form, their matrix names,
    and the rows that bound them over a batch (see ``_check_range``).

    Each matrix contributes every product of a subset of its factors with each
    power of l it uses (prefactor power plus the entry powers of its table), so the
    intermediates of the kernels are covered too.
    """
    tables = load_tables()
    rows, owners, seen = [], [], set()
    for atom in _FACTORS:  # every factor alone, and the powers of l
        row = tuple(float(atom == f) for f in _FACTORS)
        rows.append(row), owners.append(""), seen.add(row)
    for name in names:
        table = tables[name]
        powers = {table.l_power + p for p, _ in table.entries.values()}
        powers |= {p for q in powers for p in range(min(q, 0), max(q, 0) + 1)}
        factors = table.magnitude_factors
        for mask in range(1 << len(factors)):
            chosen = [f for bit, f in enumerate(factors) if mask >> bit & 1]
            for power in sorted(powers):
                row = tuple(power if f == "l" else float(f in chosen) for f in _FACTORS)
                if row not in seen and any(row):
                    rows.append(row), owners.append(name), seen.add(row)
    rows = np.array(rows)
    positive, negative = np.maximum(rows, 0), np.minimum(rows, 0)
    # bound_rows @ [log high; log low] = [largest magnitudes; -smallest magnitudes]
    bound_rows = np.block([[positive, negative], [-negative, -positive]])
    return rows, tuple(owners), bound_rows


def _log10_magnitudes(v: dict[str, np.ndarray]) -> np.ndarray:
    """(len(_FACTORS), n) log10 magnitudes per element (call under ``np.errstate(all="ignore")``).

    A closed end (r = R = 0) gives -inf and the other end rules; an exact zero
    load or eccentricity is neutral (0: it makes its terms exactly zero).
    """
    def neutral_log(x):
        return np.where(x == 0, 0.0, np.log10(np.abs(x)))

    ends = [(np.log10(R + r) + np.log10(R - r),  # pi (R^2 - r^2), without the cancellation
             2 * np.log10(R) + np.log10(1 + (r / np.where(R > 0, R, 1)) ** 2))  # R^2 + r^2
            for r, R in ((v["ri"], v["Ri"]), (v["rj"], v["Rj"]))]
    area = np.maximum(ends[0][0], ends[1][0])
    radius2 = np.maximum(ends[0][1], ends[1][1])
    inertia = np.maximum(ends[0][0] + ends[0][1], ends[1][0] + ends[1][1])
    eccentricity = np.max(np.abs([v["e_i"], v["e_j"], v["f_i"], v["f_j"]]), axis=0)
    return np.array([np.log10(v["length"]), area, inertia, radius2, np.log10(v["rho"]),
                     np.log10(v["E"]), np.log10(v["G"]) + np.log10(v["kappa"]), neutral_log(v["P"]),
                     neutral_log(eccentricity)])


def extremes(*arrays: np.ndarray, zero_is_neutral: bool = False) -> np.ndarray:
    """(2, k): the smallest and largest magnitude of each array (an exact zero counts as 1
    where it is neutral, i.e. makes its terms exactly zero: no load, no eccentricity)."""
    out = np.empty((2, len(arrays)))
    for k, array in enumerate(arrays):
        magnitude = np.abs(array)
        if zero_is_neutral:
            magnitude = np.where(magnitude == 0, 1.0, magnitude)
        out[0, k], out[1, k] = magnitude.min(initial=np.inf), magnitude.max(initial=0.0)
    return out


def geometry_extremes(ri: np.ndarray, Ri: np.ndarray, rj: np.ndarray, Rj: np.ndarray,
                      length: np.ndarray) -> np.ndarray:
    """(2, 3) extremes over a batch of the length, the area scale max over ends of
    (R + r)(R - r) (floating point: a product that leaves the range shows as 0 or inf)
    and the largest outer radius."""
    with np.errstate(all="ignore"):
        area = np.maximum((Ri + ri) * (Ri - ri), (Rj + rj) * (Rj - rj))
    return extremes(length, area, np.maximum(Ri, Rj))


def within_range(names: tuple[str, ...], geometry: np.ndarray, material: np.ndarray,
                 loads: np.ndarray) -> bool:
    """True if every magnitude of every element of a batch is safely inside the range.

    From the extremes (``geometry_extremes``; rho, E, G k; |P|, max |e|): inertia lies
    in [area^2, 8 R^4] and R^2 + r^2 in [area, 2 R^2] (R^2 >= area at the ruling end),
    and each magnitude is bounded by its exponents applied to the extremes. False
    (look at each element) where a bound or an extreme leaves the window.
    """
    (l_lo, a_lo, _), (l_hi, a_hi, r_hi) = geometry
    with np.errstate(all="ignore"):
        bounds = np.array([l_hi, a_hi, 8 * r_hi**4, 2 * r_hi**2, *material[1], *loads[1],
                           l_lo, a_lo, a_lo**2, a_lo, *material[0], *loads[0]])
        if not (np.isfinite(bounds).all() and (bounds > 0).all()):
            return False
        return bool((_range_checks(names)[2] @ np.log10(bounds)).max() <= _LOG10_LIMIT)


def check_range(v: dict[str, np.ndarray], names: tuple[str, ...], offset: int) -> None:
    """Element by element (where ``within_range`` is unsure): ValueError naming the input
    (and element) whose matrices would leave double precision."""
    rows, owners, _ = _range_checks(names)
    with np.errstate(all="ignore"):
        logs = _log10_magnitudes(v)
    magnitudes = rows @ logs
    bad = np.abs(magnitudes) > _LOG10_LIMIT
    if not bad.any():
        return
    element = int(np.flatnonzero(bad.any(axis=0))[0])
    check = int(np.argmax(np.abs(magnitudes[:, element]) * bad[:, element]))
    magnitude = magnitudes[check, element]
    direction = "overflow" if magnitude > 0 else "underflow"
    contributions = rows[check] * logs[:, element] * np.sign(magnitude)
    factor = _FACTORS[int(np.argmax(contributions))]
    field, value = _culprit(factor, v, element)
    owner = owners[check]
    what = f"the {load_tables()[owner].title[0].lower()}{load_tables()[owner].title[1:]}" if owner else "an intermediate"
    where = f"element {offset + element}: " if v["length"].shape[0] > 1 or offset else ""
    reason = f"{what} would {direction} double precision (magnitude ~1e{magnitude:+.0f})"
    raise InvalidValue(f"{field}: out of range ({where}{value!r}): {reason}", field, offset + element, value, reason)


def _culprit(factor: str, v: dict[str, np.ndarray], k: int) -> tuple[str, float]:
    """The input field behind a magnitude factor, and its value at element k."""
    if factor in ("area", "inertia", "radius2"):
        end = "i" if v["Ri"][k] >= v["Rj"][k] else "j"
        r, R = float(v[f"r{end}"][k]), float(v[f"R{end}"][k])
        if factor == "area" and R > 0 and (R - r) / R < 1e-3:
            return f"Cone.r{end}", r  # the wall thickness R - r
        return f"Cone.R{end}", R
    if factor == "Gk":
        G, kappa = float(v["G"][k]), float(v["kappa"][k])
        return ("Material.G", G) if abs(np.log10(G)) >= abs(np.log10(kappa)) else ("Material.shear_factor", kappa)
    if factor == "e":
        name = max(("e_i", "e_j", "f_i", "f_j"), key=lambda key: abs(v[key][k]))
        return f"eccentricity.{name}", float(v[name][k])
    field = {"l": ("Cone.length", "length"), "rho": ("Material.rho", "rho"), "E": ("Material.E", "E"),
             "P": ("axial_load", "P")}[factor]
    return field[0], float(v[field[1]][k])
