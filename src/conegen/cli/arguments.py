"""The command line's parser and value types: numbers, integers, PNG names, speed ranges
(``START:STOP:COUNT`` in rev/min, checked by the one speeds rule,
``conegen.units.check_speeds``), and the negative-number rule (``--opt -1e5`` is a
value). A bad value is one line naming the option, exit status 2."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from ..units import check_speeds


class UsageError(Exception):
    """A bad command-line value; the message names the field."""


class Parser(argparse.ArgumentParser):
    """argparse with bad values reported as one line and exit status 2, and no abbreviations."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, allow_abbrev=False, **kwargs)

    def error(self, message: str) -> None:  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: {message}\n")


def _read(text: str, convert, what: str):
    try:
        return convert(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"not {what}: {text!r}") from error


def number(text: str) -> float:
    return _read(text, float, "a number")


def finite(text: str) -> float:
    value = number(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def integer(text: str) -> int:
    return _read(text, int, "an integer")


def positive_integer(text: str) -> int:
    value = integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1: {text!r}")
    return value


def png(text: str) -> Path:
    if not text.lower().endswith(".png"):
        raise argparse.ArgumentTypeError(f"plots are written as PNG: a .png file name, got {text!r}")
    return Path(text)


SPEEDS_HELP = "START:STOP:COUNT, rev/min (COUNT equally spaced speeds, both ends included)"


def speed_range(text: str) -> np.ndarray:
    """START:STOP:COUNT in rev/min -> COUNT speeds (rev/min), START to STOP inclusive, a
    sweep by ``check_speeds``; its message names the range typed, argparse's the option:
    "argument --speeds: 1000:1000:5: must be strictly increasing, ..."."""
    parts = text.split(":")
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected START:STOP:COUNT (rev/min), got {text!r}")
    try:
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"expected START:STOP:COUNT (numbers, COUNT an integer), "
                                         f"got {text!r}") from error
    if count < 1 or (count == 1 and start != stop):
        raise argparse.ArgumentTypeError(f"COUNT must be >= 2 (or 1 with START = STOP), got {text!r}")
    with np.errstate(invalid="ignore"):  # an infinite end: check_speeds names it
        speeds = np.linspace(start, stop, count)
    try:
        return check_speeds(speeds, text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


_VALUE_TYPES = (number, finite, speed_range)
"""The types whose values may start with '-' (a negative number, a range from a negative START)."""


def negative_value(token: str) -> bool:
    """A token that is a negative number or a range starting with one, not an option."""
    if not token.startswith("-"):
        return False
    try:
        float(token.split(":")[0])
    except ValueError:
        return False
    return True


def numeric_options(top: argparse.ArgumentParser) -> set[str]:
    """Option strings, of every command, that take a value of ``_VALUE_TYPES``."""
    options = set()
    for action in top._actions:
        if isinstance(action, argparse._SubParsersAction):
            for command in action.choices.values():
                for inner in command._actions:
                    if inner.type in _VALUE_TYPES:
                        options.update(inner.option_strings)
    return options


def attach_negative_values(argv: list[str], options: set[str]) -> list[str]:
    """``--opt -1e5`` -> ``--opt=-1e5``: argparse takes '-1e5' for an option otherwise."""
    out: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        if token in options and i + 1 < len(argv) and negative_value(argv[i + 1]):
            out.append(f"{token}={argv[i + 1]}")
            i += 2
            continue
        out.append(token)
        i += 1
    return out
