"""The one rule for the speeds of a sweep (``campbell``, ``stability``, the CLI's ``--speeds``).

A sweep is a 1-D array of at least one finite speed, strictly increasing: the Campbell
tracking follows each mode from one speed to the next and brackets crossings between
neighbouring samples, the stability search brackets the onset the same way. The sign is
free (a negative speed spins the rotor the other way). The unit is the caller's (rad/s in
the API, rev/min on the command line); ``name`` is the caller's name of the values, so the
message names what the user typed.

>>> check_speeds([0.0, 100.0]).tolist()
[0.0, 100.0]
>>> check_speeds([1000.0, 1000.0], "--speeds")
Traceback (most recent call last):
...
ValueError: --speeds: must be strictly increasing, got 1000 then 1000 (values 0 and 1)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["check_speeds"]


def check_speeds(values: Sequence[float] | np.ndarray, name: str = "speeds") -> np.ndarray:
    """``values`` as a new float array if they are a sweep (1-D, at least one value, finite,
    strictly increasing); else ``ValueError`` naming ``name`` and the first offending value."""
    try:
        speeds = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be numbers, got {values!r}") from None
    if speeds.ndim != 1:
        raise ValueError(f"{name}: must be a 1-D sequence of speeds, got shape {speeds.shape}")
    if speeds.size < 1:
        raise ValueError(f"{name}: needs at least one speed")
    bad = np.flatnonzero(~np.isfinite(speeds))
    if bad.size:
        raise ValueError(f"{name}: must be finite, got {float(speeds[bad[0]])!r} (value {bad[0]})")
    steps = np.flatnonzero(np.diff(speeds) <= 0)
    if steps.size:
        i = int(steps[0])
        raise ValueError(f"{name}: must be strictly increasing, got {speeds[i]:g} then {speeds[i + 1]:g} "
                         f"(values {i} and {i + 1})")
    return speeds
