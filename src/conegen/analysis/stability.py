"""Stability: the onset speed of instability, where the lowest log decrement crosses zero."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from ..rotor.system import RotorSystem
from ..units import check_speeds
from .modal import modes
from .results import Mode, Stability
from .roots import bracketed_root
from .tolerances import STABILITY_TOL


def stability(system: RotorSystem, speeds: Sequence[float], k: int = 12, *,
              progress: Callable[[int, int], None] | None = None) -> Stability:
    """Onset of instability: the first speed where the lowest log decrement of the ``k``
    lowest modes falls below zero. The sampled ``speeds`` bracket it (the first sample
    with log decrement < -STABILITY_TOL after one with >= -STABILITY_TOL; tolerance of the
    round-off of undamped modes), refined by ``bracketed_root`` on
    min log_dec(Omega) + STABILITY_TOL to 1e-6 relative (the shift moves the root by
    STABILITY_TOL / slope, negligible). If the first sample is already unstable the
    onset is that sample; None if every sample is stable. ``progress(i, total)`` is called
    after each sampled speed (not during the refinement)."""
    speeds = check_speeds(speeds)

    def lowest(speed: float) -> tuple[float, Mode]:
        result = modes(system, speed, k).modes
        mode = min(result, key=lambda m: m.log_dec)
        return mode.log_dec, mode

    sampled = []
    for i, speed in enumerate(speeds):
        sampled.append(lowest(speed))
        if progress is not None:
            progress(i + 1, speeds.size)
    log_dec = np.array([d for d, _ in sampled])
    log_dec.setflags(write=False)
    unstable = np.flatnonzero(log_dec < -STABILITY_TOL)
    if unstable.size == 0:
        return Stability(None, None, log_dec)
    i = int(unstable[0])
    if i == 0:
        return Stability(float(speeds[0]), sampled[0][1], log_dec)
    onset = bracketed_root(lambda s: lowest(s)[0] + STABILITY_TOL, speeds[i - 1], speeds[i],
                   xtol=1e-7 * speeds[i], rtol=1e-6)
    return Stability(float(onset), lowest(onset)[1], log_dec)
