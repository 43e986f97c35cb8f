"""Units of speed: the one definition of rev/min against rad/s used by every layer.

>>> round(rpm_to_rad_s(60.0), 9)
6.283185307
>>> rad_s_to_rpm(np.array([0.0, 100.0 * math.pi])).round(9).tolist()
[0.0, 3000.0]
"""

from __future__ import annotations

import math

import numpy as np

RPM = 2.0 * math.pi / 60.0
"""rad/s per rev/min."""


def rpm_to_rad_s(rpm):
    """Speeds in rev/min (a number or an array) in rad/s."""
    return np.asarray(rpm, dtype=float) * RPM if np.ndim(rpm) else float(rpm) * RPM


def rad_s_to_rpm(rad_s):
    """Speeds in rad/s (a number or an array) in rev/min."""
    return np.asarray(rad_s, dtype=float) / RPM if np.ndim(rad_s) else float(rad_s) / RPM
