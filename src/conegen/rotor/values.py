"""The validators of a rotor model's values: the one place a number, an integer, a node index or
a [left, right] pair given to a model item is checked (type, finiteness, range). Every message
names the item (its ``label``: for a model file, the file, the table and its index) and the key,
and shows the value with its TOML kind (string, boolean, integer, float, array, table).

>>> number("disk", "mass", -2.0, nonnegative=True)
Traceback (most recent call last):
ValueError: disk: mass must be >= 0, got -2.0
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..element import InvalidInputType

_KINDS = {bool: "boolean", int: "integer", float: "float", str: "string", list: "array", tuple: "array",
          dict: "table"}


def kind(value: Any) -> str:
    """The kind of a value as a model file names it."""
    return _KINDS.get(type(value), type(value).__name__)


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
    result = float(value)
    if not math.isfinite(result):
        raise ValueError(f"{owner}: {key} must be finite, got {result!r}")
    if positive and result <= 0:
        raise ValueError(f"{owner}: {key} must be > 0, got {result!r}")
    if nonnegative and result < 0:
        raise ValueError(f"{owner}: {key} must be >= 0, got {result!r}")
    return result


def integer(owner: str, key: str, value: Any, *, minimum: int | None = None) -> int:
    """An integer (not a bool, not a float), at least ``minimum``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InvalidInputType(f"{owner}: {key} must be an integer, got {kind(value)} {show(value)}")
    if minimum is not None and value < minimum:
        raise ValueError(f"{owner}: {key} must be >= {minimum}, got {int(value)!r}")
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
