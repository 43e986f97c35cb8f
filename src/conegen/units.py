"""Speeds: the one definition of rev/min against rad/s, the bound on a speed's magnitude
(``MAX_SPEED_RPM``) and the one rule of a list of speeds (``check_speeds``), used by every layer.

>>> round(rpm_to_rad_s(60.0), 9)
6.283185307
>>> rad_s_to_rpm(np.array([0.0, 100.0 * math.pi])).round(9).tolist()
[0.0, 3000.0]
>>> check_speeds([0.0, 100.0]).tolist()
[0.0, 100.0]
>>> check_speeds([1000.0, 1000.0], "--speeds")
Traceback (most recent call last):
...
ValueError: --speeds: must be strictly increasing, got 1000 then 1000 (values 0 and 1)
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

RPM = 2.0 * math.pi / 60.0
"""rad/s per rev/min."""

MAX_SPEED_RPM = 1e8
"""The largest magnitude of a speed, rev/min (about 1e7 rad/s; 700 times an ultracentrifuge's).
The gyroscopic and unbalance terms grow as Omega and Omega^2: past about 1e11 rev/min they swamp a
shaft's stiffness in double precision and the roots found are noise (the examples' modes follow
their 1/Omega law to 1e10 rev/min); the bound keeps three decades of margin."""


def rpm_to_rad_s(rpm):
    """Speeds in rev/min (a number or an array) in rad/s."""
    return np.asarray(rpm, dtype=float) * RPM if np.ndim(rpm) else float(rpm) * RPM


def rad_s_to_rpm(rad_s):
    """Speeds in rad/s (a number or an array) in rev/min."""
    return np.asarray(rad_s, dtype=float) / RPM if np.ndim(rad_s) else float(rad_s) / RPM


def check_speeds(values: Sequence[float] | np.ndarray, name: str = "speeds", *, rpm: bool = False) -> np.ndarray:
    """``values`` as a new float array if they are a list of speeds: 1-D, at least one value,
    finite, at most ``MAX_SPEED_RPM`` in magnitude, strictly increasing (a sweep's Campbell
    tracking follows each mode from one speed to the next and brackets crossings between
    neighbours; a bearing table interpolates between its speeds). The sign is free (a negative
    speed spins the rotor the other way); the unit is rad/s, rev/min with ``rpm``. Else
    ``ValueError`` naming ``name`` (the caller's name of the values, so the message names what the
    user typed) and the first offending value."""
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
    limit, unit = (MAX_SPEED_RPM, "rev/min") if rpm else (MAX_SPEED_RPM * RPM, "rad/s")
    bad = np.flatnonzero(np.abs(speeds) > limit)
    if bad.size:
        raise ValueError(f"{name}: must be at most {limit:.4g} {unit} in magnitude (conegen.units.MAX_SPEED_RPM), "
                         f"got {float(speeds[bad[0]]):g} (value {bad[0]})")
    steps = np.flatnonzero(np.diff(speeds) <= 0)
    if steps.size:
        i = int(steps[0])
        raise ValueError(f"{name}: must be strictly increasing, got {speeds[i]:g} then {speeds[i + 1]:g} "
                         f"(values {i} and {i + 1})")
    return speeds
