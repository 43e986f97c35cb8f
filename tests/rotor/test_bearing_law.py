"""A new bearing law is one class: any object with ``node``, ``label`` and ``coefficients(speed)``
(``conegen.rotor.model.BearingLaw``) is stamped into the system and seen by every analysis. Here a
law whose stiffness grows with the square of the speed, k(Omega) = k0 + k2 Omega^2, checked against
the same coefficients given as a constant ``Bearing`` at each speed (exactly the same matrices, so
the same modes) and against a tabulated ``Bearing`` in a Campbell sweep."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from conegen import analysis
from conegen.rotor import values
from conegen.rotor.model import Bearing, BearingLaw, Rotor, Segment, ShaftMaterial
from conegen.rotor.system import assemble

STEEL = ShaftMaterial.from_nu("steel", 2.1e11, 0.3, 7800.0)


@dataclass(frozen=True)
class SpeedStiffenedBearing:
    """Isotropic stiffness k0 + k2 Omega^2 (``stiffness`` = (k0, k2): N/m, N s^2/m) and damping
    (N s/m) at a node."""

    node: int
    stiffness: tuple[float, float]
    damping: float
    label: str = "speed-stiffened bearing"

    def __post_init__(self) -> None:
        object.__setattr__(self, "node", values.node(self.label, self.node))
        object.__setattr__(self, "stiffness", values.pair(self.label, "stiffness", self.stiffness, nonnegative=True))
        object.__setattr__(self, "damping", values.number(self.label, "damping", self.damping, nonnegative=True))

    def coefficients(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        k0, k2 = self.stiffness
        return np.eye(2) * (k0 + k2 * speed**2), np.eye(2) * self.damping


def rotor(left, right) -> Rotor:
    return Rotor((Segment(1.0, 0.06, 0.0, STEEL, 12),), bearings=(left, right))


def test_the_law_is_a_bearing_law_and_checks_its_numbers():
    assert isinstance(SpeedStiffenedBearing(0, (1e7, 10.0), 1e3), BearingLaw)
    with pytest.raises(ValueError, match="^speed-stiffened bearing: stiffness must be >= 0, got -1.0$"):
        SpeedStiffenedBearing(0, (1e7, -1.0), 1e3)
    with pytest.raises(ValueError, match="node 13 is out of range"):
        rotor(SpeedStiffenedBearing(0, (1e7, 10.0), 1e3), SpeedStiffenedBearing(13, (1e7, 10.0), 1e3))


@pytest.mark.parametrize("speed", [0.0, 300.0, 900.0])
def test_modes_equal_those_of_constant_bearings_with_the_same_coefficients(speed):
    law = [SpeedStiffenedBearing(n, (2e7, 40.0), 2e3) for n in (0, 12)]
    k = 2e7 + 40.0 * speed**2
    constant = [Bearing(n, np.eye(2) * k, np.eye(2) * 2e3) for n in (0, 12)]
    got = analysis.modes(assemble(rotor(*law)), speed, k=6)
    want = analysis.modes(assemble(rotor(*constant)), speed, k=6)
    np.testing.assert_array_equal(got.frequency_hz, want.frequency_hz)
    np.testing.assert_array_equal([m.log_dec for m in got.modes], [m.log_dec for m in want.modes])


def test_campbell_sees_the_law_at_every_speed():
    """Against a tabulated ``Bearing`` sampled at the sweep's speeds (linear interpolation is exact
    there): the same tracked frequencies to 1e-12 relative; and the stiffening is seen: the lowest
    track rises by over 30 % from rest to the top speed, against under 1 % on constant bearings
    (the bare shaft's gyroscopic effect)."""
    speeds = np.linspace(0.0, 1500.0, 7)
    law = [SpeedStiffenedBearing(n, (5e6, 20.0), 1e3) for n in (0, 12)]
    table = [Bearing(n, [np.eye(2) * (5e6 + 20.0 * s**2) for s in speeds], [np.eye(2) * 1e3] * speeds.size,
                     speeds=speeds) for n in (0, 12)]
    got = analysis.campbell(assemble(rotor(*law)), speeds, k=4, orders=())
    want = analysis.campbell(assemble(rotor(*table)), speeds, k=4, orders=())
    np.testing.assert_allclose(got.frequency_hz, want.frequency_hz, rtol=1e-12)
    assert got.frequency_hz[-1, 0] > 1.3 * got.frequency_hz[0, 0]
    constant = [Bearing(n, np.eye(2) * 5e6, np.eye(2) * 1e3) for n in (0, 12)]
    plain = analysis.campbell(assemble(rotor(*constant)), speeds, k=4, orders=()).frequency_hz
    assert abs(plain[-1, 0] / plain[0, 0] - 1) < 0.01
