"""The one speeds rule (``conegen.units.check_speeds``): what passes, and a message
naming the caller's field (``speeds`` in the API, the range typed after ``--speeds`` on the
command line) and the first offending value."""

from __future__ import annotations

import doctest
import math

import numpy as np
import pytest

from conegen import units
from conegen.units import check_speeds


@pytest.mark.parametrize("values", [[0.0], [5.0], [0.0, 1.0], [-100.0, 0.0, 100.0], np.linspace(0, 6000, 41),
                                    (1, 2, 3)])
def test_a_sweep_passes_as_a_new_float_array(values):
    result = check_speeds(values)
    assert result.dtype == float and result.ndim == 1
    np.testing.assert_array_equal(result, np.asarray(values, dtype=float))
    if isinstance(values, np.ndarray):
        assert not np.shares_memory(result, values)


@pytest.mark.parametrize("values, message", [
    ([], "speeds: needs at least one speed"),
    ([[0.0, 1.0]], "speeds: must be a 1-D sequence of speeds, got shape (1, 2)"),
    (3.0, "speeds: must be a 1-D sequence of speeds, got shape ()"),
    ([0.0, math.nan], "speeds: must be finite, got nan (value 1)"),
    ([0.0, math.inf], "speeds: must be finite, got inf (value 1)"),
    ([1000.0, 1000.0, 1000.0], "speeds: must be strictly increasing, got 1000 then 1000 (values 0 and 1)"),
    ([0.0, 2.0, 1.0], "speeds: must be strictly increasing, got 2 then 1 (values 1 and 2)"),
    (["fast"], "speeds: must be numbers, got ['fast']"),
    ([0.0, 1.1e7], "speeds: must be at most 1.047e+07 rad/s in magnitude (conegen.units.MAX_SPEED_RPM), "
                   "got 1.1e+07 (value 1)"),
    ([-1e300, 0.0], "speeds: must be at most 1.047e+07 rad/s in magnitude (conegen.units.MAX_SPEED_RPM), "
                    "got -1e+300 (value 0)"),
])
def test_the_api_message_names_speeds(values, message):
    with pytest.raises(ValueError) as error:
        check_speeds(values)
    assert str(error.value) == message


def test_the_message_names_the_field_given():
    with pytest.raises(ValueError, match=r"^--speeds: must be strictly increasing, got 1000 then 1000"):
        check_speeds(np.linspace(1000.0, 1000.0, 5), "--speeds")


def test_the_bound_of_a_speed_in_either_unit():
    """MAX_SPEED_RPM bounds speeds in rev/min (``rpm=True``) and the same speed in rad/s."""
    check_speeds([-units.MAX_SPEED_RPM, units.MAX_SPEED_RPM], rpm=True)
    check_speeds([units.MAX_SPEED_RPM * units.RPM])
    with pytest.raises(ValueError, match=r"^--speeds: must be at most 1e\+08 rev/min in magnitude"):
        check_speeds([0.0, 1.5 * units.MAX_SPEED_RPM], "--speeds", rpm=True)


def test_the_module_examples():
    result = doctest.testmod(units)
    assert result.attempted >= 4 and result.failed == 0
