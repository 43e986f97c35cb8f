"""Closed-form whirl frequencies of a spinning, pinned-pinned uniform Timoshenko shaft.

Independent of conegen (NumPy only). Complex lateral displacement u = v + i w and
bending rotation psi; for a whirl e^{i omega t} (omega > 0: forward, in the spin
sense) the Timoshenko equations of a shaft spinning at Omega are

    kappa (u'' - psi') + rho A omega^2 u = 0,                       kappa = k G A
    E I psi'' + kappa (u' - psi) + rho I (omega^2 - 2 Omega omega) psi = 0,

the gyroscopic moment coming from the polar inertia rho Ip = 2 rho I. For a
backward whirl at frequency omega > 0 the rotatory term is rho I (omega^2 + 2
Omega omega). Pinned ends (u = 0, E I psi' = 0) are satisfied exactly by
u = U sin(a x), psi = Psi cos(a x), a = n pi / L, so

    (rho A omega^2 - kappa a^2) (J - E I a^2 - kappa) - kappa^2 a^2 = 0,
    J = rho I (omega^2 -/+ 2 Omega omega),

a quartic in omega; its smallest positive root is the bending branch (the larger
one is the shear-thickness branch).
"""

from __future__ import annotations

import math

import numpy as np


def section(d: float) -> tuple[float, float]:
    """Area and diametral second moment of a solid circle of diameter d."""
    return math.pi * d**2 / 4, math.pi * d**4 / 64


def whirl_frequency(n: int, speed: float, *, L: float, d: float, E: float, G: float, rho: float, k: float,
                    direction: str = "forward") -> float:
    """Whirl frequency (rad/s) of mode n, spin speed Omega (rad/s), "forward" or "backward"."""
    A, I = section(d)
    a = n * math.pi / L
    kappa = k * G * A
    s = -1.0 if direction == "forward" else 1.0
    # (rho A w^2 - kappa a^2) (rho I w^2 + s 2 rho I Omega w - (E I a^2 + kappa)) - kappa^2 a^2
    p1 = np.array([rho * A, 0.0, -kappa * a**2])
    p2 = np.array([rho * I, s * 2 * rho * I * speed, -(E * I * a**2 + kappa)])
    poly = np.polymul(p1, p2)
    poly[-1] -= kappa**2 * a**2
    roots = np.roots(poly)
    real = roots[(np.abs(roots.imag) <= 1e-9 * np.abs(roots)) & (roots.real > 0)].real
    omega = float(real.min())
    derivative = np.polyder(poly)
    for _ in range(50):  # Newton polish of the companion-matrix root
        step = np.polyval(poly, omega) / np.polyval(derivative, omega)
        omega -= step
        if abs(step) <= 1e-15 * omega:
            break
    return float(omega)


def timoshenko_static(n: int, *, L: float, d: float, E: float, G: float, rho: float, k: float) -> float:
    """Non-rotating Timoshenko frequency (rad/s), the quadratic in omega^2 solved directly:
    (rho A w^2 - kappa a^2)(rho I w^2 - E I a^2 - kappa) = kappa^2 a^2."""
    A, I = section(d)
    a = n * math.pi / L
    kappa = k * G * A
    c2, c1 = rho * A * rho * I, -(rho * A * (E * I * a**2 + kappa) + rho * I * kappa * a**2)
    c0 = kappa * a**2 * E * I * a**2
    disc = math.sqrt(c1 * c1 - 4 * c2 * c0)
    return math.sqrt(2 * c0 / (-c1 + disc))  # the smaller root, without cancellation


def euler_bernoulli(n: int, *, L: float, d: float, E: float, rho: float) -> float:
    """Euler-Bernoulli frequency (rad/s): (n pi / L)^2 sqrt(E I / rho A)."""
    A, I = section(d)
    return (n * math.pi / L) ** 2 * math.sqrt(E * I / (rho * A))
