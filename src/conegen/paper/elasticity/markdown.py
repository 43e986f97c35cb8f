"""The Markdown of Example 3 for the report: the table per angle and the conclusions, stated from the numbers."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .comparison import ElasticityComparison
from .solid import TERMS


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
    last = results[0]
    alpha = last.angles_deg[-1]
    f_element, f_solid = (np.linalg.inv(np.array(K[-1])) for K in (last.K_element, last.K_elasticity))
    coupling = [K[-1][0][1] ** 2 / (K[-1][0][0] * K[-1][1][1]) for K in (last.K_elasticity, last.K_element)]
    parts.append(
        f"At {alpha:g} deg the cone is a flaring shell rather than a beam, and the loads on the face normal to "
        f"the axis act largely across the inclined wall (a fraction sin(alpha) = {math.sin(math.radians(alpha)):.2f} "
        "of the moment's axial traction is normal to the wall), which bends locally; the beam's sections stay "
        f"plane and rigid. So K22 of the element is {last.K22_ratio[-1]:.2f} times the solid's, and in "
        f"flexibility the gap is wider: the element's tip deflection under a force is "
        f"{f_element[0, 0] / f_solid[0, 0]:.3f} of the solid's: f11 = 1 / (K11 (1 - c)) with c = K12^2 / (K11 K22) "
        f"(1 for a singular stiffness), and c is {coupling[0]:.3f} for the solid against {coupling[1]:.3f} for the "
        f"element, which makes 1 / (1 - c) {1 / (1 - coupling[0]):.1f} against {1 / (1 - coupling[1]):.2f}: the "
        "stiffness terms alone understate the difference.")
    return " ".join(parts)


def _join(values: Sequence[str]) -> str:
    return ", ".join(values[:-1]) + " and " + values[-1] if len(values) > 1 else "".join(values)


def zero_angle_conclusions(results: Sequence[ElasticityComparison]) -> str:
    """The tube (0 deg) at several lengths: the stiffness ratios, where K11's deviation changes sign, and
    the flexibility differences (f22's offset, as a rigid root length; f11's ratio), stated from the numbers."""
    tubes = sorted((r for r in results if 0.0 in r.angles_deg), key=lambda r: r.length_m)
    index = [r.angles_deg.index(0.0) for r in tubes]
    lengths = [f"{r.length_m:g}" for r in tubes]
    ratios = [f"{r.K11_ratio[i]:.4f}, {r.K12_ratio[i]:.4f}, {r.K22_ratio[i]:.4f} (L = {L} m)"
              for r, i, L in zip(tubes, index, lengths)]
    text = [f"At 0 deg (a tube: the element is then the Timoshenko cantilever itself) the element / elasticity "
            f"ratios K11, K12, K22 are {_join(ratios)}."]
    deviation = np.array([r.K11_ratio[i] - 1.0 for r, i in zip(tubes, index)])
    changes = [f"between L = {lengths[k]} and {lengths[k + 1]} m" for k in range(len(tubes) - 1)
               if deviation[k] * deviation[k + 1] < 0]
    if changes:
        text.append(f"The deviation of K11 from 1 changes sign {_join(changes)}: it follows no power "
                    "of L.")
    element = [np.linalg.inv(np.array(r.K_element[i])) for r, i in zip(tubes, index)]
    solid = [np.linalg.inv(np.array(r.K_elasticity[i])) for r, i in zip(tubes, index)]
    offset = np.array([s[1, 1] - e[1, 1] for s, e in zip(solid, element)])
    root_mm = np.array([-1e3 * d / e[1, 1] * r.length_m for d, e, r in zip(offset, element, tubes)])
    spread = float(np.ptp(offset) / abs(offset.mean()))
    share = [f"{d / e[1, 1]:+.2%}" for d, e in zip(offset, element)]
    stiffer = offset.mean() < 0
    constant = spread < 0.05
    same = (f"by {abs(offset.mean()):.3e} rad/(N m) at every length (within {spread:.1%})" if constant else
            f"by {abs(offset).min():.3e} to {abs(offset).max():.3e} rad/(N m)")
    text.append(f"In flexibility, the solid's rotation under a moment, f22, is {'below' if stiffer else 'above'} the "
                f"element's {same}, as if the cantilever were {abs(root_mm.mean()):.2f} mm "
                f"{'shorter' if stiffer else 'longer'} (f22 of the beam is L / EI): a share of f22 of "
                f"{', '.join(share)} at L = {', '.join(lengths)} m{', falling as 1/L' if constant else ''}.")
    tip = [s[0, 0] / e[0, 0] for s, e in zip(solid, element)]
    text.append(f"The solid's tip deflection under a force, f11, is {', '.join(f'{t:.4f}' for t in tip)} times the "
                "element's at those lengths.")
    return " ".join(text)
