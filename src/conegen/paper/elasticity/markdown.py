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

