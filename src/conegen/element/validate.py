"""Validation of numeric inputs: what the element API accepts, and the errors naming the field.

Accepted: a real number (``int``, ``float``, a NumPy integer or floating scalar,
any ``numbers.Real`` but ``bool``) or a 1-D list, tuple or array of them. Anything
else raises ``InvalidInputType`` (a ``TypeError`` that is also a ``ValueError``)
naming the field; a wrong shape raises ``ValueError`` naming the field, and a bad
value ``InvalidValue`` (a ``ValueError``) naming the field and, in a batch, the
element, and holding both (so that a caller can name them its own way).
"""

from __future__ import annotations

import numbers

import numpy as np


class InvalidInputType(TypeError, ValueError):
    """An input of the wrong type; a ``ValueError`` too, so ``except ValueError`` catches every bad input."""


class InvalidValue(ValueError):
    """A value out of its range: the message, and its ``field`` (e.g. "Material.E"), ``element``
    (its index in the caller's batch), ``value`` and ``reason`` (the message without the field,
    the element and the value)."""

    def __init__(self, message: str, field: str, element: int, value: float, reason: str) -> None:
        super().__init__(message)
        self.field, self.element, self.value, self.reason = field, element, value, reason


def describe(value) -> str:
    text = repr(value)
    return f"{type(value).__name__} {text if len(text) <= 40 else text[:37] + '...'}"


def wrong_type(name: str, value, expected: str = "a real number or a 1-D array of real numbers"):
    return InvalidInputType(f"{name}: expected {expected}, got {describe(value)}")


def is_real_number(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def real_array(name: str, value) -> np.ndarray:
    """A fresh 1-D float64 array of the real number(s) in ``value`` (see the module docstring)."""
    if type(value) is float or type(value) is int:  # the common case, fast
        try:
            return np.array([float(value)])
        except OverflowError:
            raise ValueError(f"{name}: out of range: too large for double precision") from None
    if isinstance(value, np.ndarray):
        array = value
    elif is_real_number(value) or isinstance(value, (list, tuple)):
        try:
            array = np.array(value)
        except (TypeError, ValueError) as error:  # ragged nesting
            raise ValueError(f"{name}: not a scalar or a 1-D array ({error})") from None
    else:
        raise wrong_type(name, value)
    kind = array.dtype.kind
    if kind == "O":  # Python integers beyond int64, Fractions, or foreign objects
        items = array.reshape(-1)
        for item in items:
            if not is_real_number(item):
                raise wrong_type(name, item)
        try:
            converted = np.array([float(item) for item in items]).reshape(array.shape)
        except OverflowError:
            raise ValueError(f"{name}: out of range: too large for double precision") from None
    elif kind in "iu" or (kind == "f" and array.dtype.itemsize <= 8):
        converted = array.astype(np.float64)  # a copy
    elif kind == "f":  # long double: may exceed the double range
        with np.errstate(over="ignore"):
            converted = array.astype(np.float64)
        if np.any(np.isfinite(array) & ~np.isfinite(converted)):
            raise ValueError(f"{name}: out of range: too large for double precision")
    else:
        what = {"b": "booleans", "c": "complex numbers (the imaginary part would be lost)",
                "U": "strings", "S": "bytes", "M": "dates", "m": "time deltas"}.get(kind, array.dtype)
        raise InvalidInputType(f"{name}: expected real numbers, got an array of {what}")
    if converted.ndim > 1:
        raise ValueError(f"{name}: must be a scalar or a 1-D array, got shape {converted.shape}")
    return np.atleast_1d(converted)


def real_scalar(name: str, value) -> float:
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if not is_real_number(value):
        raise wrong_type(name, value, "one real number")
    try:
        number = float(value)
    except OverflowError:
        raise ValueError(f"{name}: out of range: too large for double precision") from None
    if not np.isfinite(number):
        raise ValueError(f"{name}: must be finite ({number!r})")
    return number


def _fail(name: str, message: str, bad: np.ndarray, values: np.ndarray) -> None:
    index = int(np.flatnonzero(bad)[0])
    value = float(values[index])
    where = f" (element {index}: {value!r})" if values.shape[0] > 1 else f" ({value!r})"
    raise InvalidValue(f"{name}: {message}{where}", name, index, value, message)


def require(name: str, values: np.ndarray, ok: np.ndarray, message: str) -> None:
    if not ok.all():
        _fail(name, message, ~ok, values)


def require_finite(name: str, values: np.ndarray) -> None:
    require(name, values, np.isfinite(values), "must be finite")


def batch_length(owner: str, arrays: dict[str, np.ndarray], n: int | None = None) -> int:
    """The batch length n of arrays of length 1 or n (the first length other than 1 when n
    is None); ValueError naming the first array of another length."""
    if n is None:
        n = next((a.shape[0] for a in arrays.values() if a.shape[0] != 1), 1)
    for key, a in arrays.items():
        if a.shape[0] != 1 and a.shape[0] != n:
            raise ValueError(f"{owner}{key}: length {a.shape[0]} does not match the {n} elements")
    return n


def frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a)  # an owned, contiguous copy (a broadcast view becomes real)
    a.setflags(write=False)
    return a
