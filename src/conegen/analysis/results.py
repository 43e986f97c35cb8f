"""Typed results of the rotor analyses (``conegen.analysis``): modes, Campbell diagrams with
critical speeds, unbalance responses, stability and static deflection."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Mode:
    """One underdamped mode: eigenvalue lambda (Im > 0), damped frequency |Im lambda|/2pi (Hz),
    log decrement -2 pi Re lambda/|Im lambda|, damping ratio -Re lambda/|lambda|, whirl
    ("forward" | "backward" | "mixed") and complex shape on the full DOF set (the largest
    translation |v| or |w| is 1 + 0i)."""

    eigenvalue: complex
    frequency_hz: float
    log_dec: float
    damping_ratio: float
    whirl: str
    shape: np.ndarray


@dataclass(frozen=True)
class ModalResult:
    """The modes at one spin speed (rad/s), ascending damped frequency; solver "dense" | "sparse"."""

    speed: float
    modes: tuple[Mode, ...]
    solver: str
    frame: str = "fixed"

    @property
    def frequency_hz(self) -> np.ndarray:
        return np.array([m.frequency_hz for m in self.modes])


@dataclass(frozen=True)
class CriticalSpeed:
    """A tracked mode's frequency crossing order * speed / 2 pi: speed (rad/s), order, tracked
    mode index (Campbell column), frequency (Hz) of the mode there, its whirl."""

    speed: float
    order: float
    mode: int
    frequency_hz: float
    whirl: str


@dataclass(frozen=True)
class Campbell:
    """Tracked modes over speeds: frequency_hz, log_dec, whirl (S, K); mac (S - 1, K) is the
    MAC of each tracked mode between neighbouring speeds (1: the same shape)."""

    speeds: np.ndarray
    frequency_hz: np.ndarray
    log_dec: np.ndarray
    whirl: np.ndarray
    orders: tuple[float, ...]
    critical_speeds: tuple[CriticalSpeed, ...]
    mac: np.ndarray


@dataclass(frozen=True)
class Response:
    """Steady unbalance response at ``nodes``: translations Re(X e^{i Omega t}), v and w (S, n_nodes)."""

    speeds: np.ndarray
    nodes: tuple[int, ...]
    v: np.ndarray
    w: np.ndarray

    @property
    def v_amplitude(self) -> np.ndarray:
        return np.abs(self.v)

    @property
    def w_amplitude(self) -> np.ndarray:
        return np.abs(self.w)

    @property
    def v_phase_deg(self) -> np.ndarray:
        return np.degrees(np.angle(self.v))

    @property
    def w_phase_deg(self) -> np.ndarray:
        return np.degrees(np.angle(self.w))

    @property
    def major_axis(self) -> np.ndarray:
        """Semi-major axis of the elliptic orbit: sqrt((|V|^2 + |W|^2 + |V^2 + W^2|) / 2)."""
        return np.sqrt((np.abs(self.v) ** 2 + np.abs(self.w) ** 2 + np.abs(self.v**2 + self.w**2)) / 2)

    @property
    def minor_axis(self) -> np.ndarray:
        """Semi-minor axis: sqrt((|V|^2 + |W|^2 - |V^2 + W^2|) / 2)."""
        d = np.abs(self.v) ** 2 + np.abs(self.w) ** 2 - np.abs(self.v**2 + self.w**2)
        return np.sqrt(np.maximum(d, 0.0) / 2)


@dataclass(frozen=True)
class Stability:
    """Onset speed of instability (rad/s, None if stable over the range), the mode losing
    stability there, and the lowest log decrement over the modes at each speed."""

    onset_speed: float | None
    mode: Mode | None
    log_dec: np.ndarray


@dataclass(frozen=True)
class Static:
    """Static displacement (full DOF set) and reactions (label, node, force_v, force_w) in N:
    the forces the supports and bearings apply to the rotor."""

    displacement: np.ndarray
    reactions: tuple[tuple[str, int, float, float], ...]


