"""The validators of a rotor model's values: the one place a number, an integer, a node index or
a [left, right] pair given to a model item is checked (type, finiteness, range). Every message
names the item (its ``label``: for a model file, the file, the table and its index) and the key,
and shows the value with its TOML kind (string, boolean, integer, float, array, table), its
control characters escaped (``printable``).

A node item's coefficient (a mass, an inertia, a bearing's stiffness or damping, an unbalance)
enters the global matrices as it is, and the analyses multiply it by speeds and frequencies
squared: it is 0 or of a magnitude within ``COEFFICIENT_RANGE`` (``coefficient``), as the element
layer holds the element matrices inside double precision (``conegen.element.magnitudes``).

>>> number("disk", "mass", -2.0, nonnegative=True)
Traceback (most recent call last):
ValueError: disk: mass must be >= 0, got -2.0
>>> coefficient("disk", "mass", 1e300)
Traceback (most recent call last):
ValueError: disk: mass must be 0 or of magnitude 1e-250 to 1e+250, got 1e+300
>>> print(printable("a\\x1b[31mred"))
a\\x1b[31mred
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..element import InvalidInputType

#: The magnitudes a nonzero coefficient of a node item may take: 1e250 leaves 58 decades of double
#: precision (1.8e308) for the products the analyses form with it (Omega^2 is at most 1e14 rad^2/s^2
#: at ``conegen.units.MAX_SPEED_RPM``); 1e-250 keeps the responses it drives out of the subnormals.
COEFFICIENT_RANGE = (1e-250, 1e250)

_KINDS = {bool: "boolean", int: "integer", float: "float", str: "string", list: "array", tuple: "array",
          dict: "table"}


def kind(value: Any) -> str:
    """The kind of a value as a model file names it."""
    return _KINDS.get(type(value), type(value).__name__)


def printable(text: str) -> str:
    """``text`` with every character that is not printable (control characters, terminal escape
    sequences, bidirectional overrides) escaped as repr() would, so that it cannot act on a terminal."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def show(value: Any) -> str:
    """A value for a message: its repr, cut at 60 characters."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _is_number(value: Any) -> bool:
    return not isinstance(value, bool) and isinstance(value, (int, float, np.integer, np.floating))


def number(owner: str, key: str, value: Any, *, positive: bool = False, nonnegative: bool = False) -> float:
    """A finite real number (> 0 with ``positive``, >= 0 with ``nonnegative``) as a float."""
    if not _is_number(value):
        raise InvalidInputType(f"{owner}: {key} must be a number, got {kind(value)} {show(value)}")
    try:
        result = float(value)
    except OverflowError:  # an integer beyond the range of double precision
        raise ValueError(f"{owner}: {key} must be finite (within double precision, 1.8e308), "
                         f"got {kind(value)} {show(value)}") from None
    if not math.isfinite(result):
        raise ValueError(f"{owner}: {key} must be finite, got {result!r}")
    if positive and result <= 0:
        raise ValueError(f"{owner}: {key} must be > 0, got {result!r}")
    if nonnegative and result < 0:
        raise ValueError(f"{owner}: {key} must be >= 0, got {result!r}")
    return result


def coefficient(owner: str, key: str, value: Any, *, nonnegative: bool = False) -> float:
    """A ``number`` that is 0 or of a magnitude within ``COEFFICIENT_RANGE``."""
    result = number(owner, key, value, nonnegative=nonnegative)
    check_magnitudes(owner, key, np.array([result]))
    return result


def check_magnitudes(owner: str, key: str, array: np.ndarray, names: Any = None) -> None:
    """ValueError unless every entry of a finite ``array`` is 0 or within ``COEFFICIENT_RANGE``;
    ``names(index)`` names an entry (default: ``key`` itself)."""
    low, high = COEFFICIENT_RANGE
    magnitude = np.abs(array)
    bad = np.flatnonzero((magnitude > high) | ((magnitude < low) & (magnitude > 0)))
    if bad.size:
        index = np.unravel_index(bad[0], array.shape)
        name = key if names is None else names(index)
        raise ValueError(f"{owner}: {name} must be 0 or of magnitude {low:g} to {high:g}, "
                         f"got {float(array[index])!r}")


def integer(owner: str, key: str, value: Any, *, minimum: int | None = None) -> int:
    """An integer (not a bool, not a float), at least ``minimum``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InvalidInputType(f"{owner}: {key} must be an integer, got {kind(value)} {show(value)}")
    if minimum is not None and value < minimum:
        raise ValueError(f"{owner}: {key} must be >= {minimum}, got {show(int(value))}")
    return int(value)


def node(owner: str, value: Any) -> int:
    """A node index (its range is the rotor's to check: ``Rotor``)."""
    return integer(owner, "node", value)


def pair(owner: str, key: str, value: Any, *, nonnegative: bool = False) -> tuple[float, float]:
    """A number or [left, right]: the values at a segment's two ends."""
    if isinstance(value, (list, tuple, np.ndarray)):
        if len(value) != 2:
            raise ValueError(f"{owner}: {key} must be a number or [left, right], got an array of {len(value)} values")
        return (number(owner, key, value[0], nonnegative=nonnegative),
                number(owner, key, value[1], nonnegative=nonnegative))
    result = number(owner, key, value, nonnegative=nonnegative)
    return result, result


def choice(owner: str, key: str, value: Any, choices: tuple[str, ...]) -> str:
    """One of the strings ``choices``."""
    if not isinstance(value, str):
        raise InvalidInputType(f"{owner}: {key} must be a string, got {kind(value)} {show(value)}")
    if value not in choices:
        raise ValueError(f"{owner}: {key} must be one of {', '.join(map(repr, choices))}, got {value!r}")
    return value
