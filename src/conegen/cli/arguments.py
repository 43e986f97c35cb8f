"""The command line's parser and value types: numbers, integers, PNG names, speed ranges
(``START:STOP:COUNT`` in rev/min, at most ``MAX_SPEED_COUNT`` speeds, checked by the one speeds
rule, ``conegen.units.check_speeds``), the bound on the rotor commands' numbers
(``MAGNITUDE_LIMIT``), and the rule of values that start with '-' (``--opt -1e5`` is a value).
A bad value is one line naming the option, exit status 2."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from ..rotor.values import printable
from ..units import MAX_SPEED_RPM, check_speeds

MAX_SPEED_COUNT = 100_000
"""The most speeds a ``--speeds`` range holds (each costs at least one solve of the model)."""

MAGNITUDE_LIMIT = MAX_SPEED_RPM
"""The largest magnitude of a ``finite`` value: the bound of a speed in rev/min
(``conegen.units.MAX_SPEED_RPM``), and far beyond any gravity (m/s^2) or excitation order."""


class UsageError(Exception):
    """A bad command-line value; the message names the field."""


class Parser(argparse.ArgumentParser):
    """argparse with bad values reported as one line and exit status 2, and no abbreviations."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, allow_abbrev=False, **kwargs)

    def error(self, message: str) -> None:  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: {printable(message)}\n")


def _read(text: str, convert, what: str):
    try:
        return convert(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"not {what}: {text!r}") from error


def number(text: str) -> float:
    return _read(text, float, "a number")


def finite(text: str) -> float:
    """A finite number of magnitude at most ``MAGNITUDE_LIMIT``."""
    value = number(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    if abs(value) > MAGNITUDE_LIMIT:
        raise argparse.ArgumentTypeError(f"must be at most {MAGNITUDE_LIMIT:g} in magnitude (the bound of the rotor "
                                         f"commands' numbers; of a speed, rev/min: conegen.units.MAX_SPEED_RPM), "
                                         f"got {text!r}")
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


SPEEDS_HELP = (f"START:STOP:COUNT, rev/min (COUNT equally spaced speeds, both ends included; COUNT at most "
               f"{MAX_SPEED_COUNT:,}, speeds at most {MAX_SPEED_RPM:g} in magnitude)")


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
    if count > MAX_SPEED_COUNT:
        raise argparse.ArgumentTypeError(f"COUNT must be at most {MAX_SPEED_COUNT:,} (each speed is one solve "
                                         f"of the model), got {text!r}")
    for end, value, typed in (("START", start, parts[0]), ("STOP", stop, parts[1])):  # linspace makes NaN of inf
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text}: must be finite, got {end} {typed!r}")
        if abs(value) > MAX_SPEED_RPM:
            raise argparse.ArgumentTypeError(f"{text}: must be at most {MAX_SPEED_RPM:g} rev/min in magnitude "
                                             f"(conegen.units.MAX_SPEED_RPM), got {end} {typed!r}")
    try:
        return check_speeds(np.linspace(start, stop, count), text, rpm=True)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def value_options(top: argparse.ArgumentParser) -> tuple[set[str], set[str]]:
    """(options that take a value, every option string) over ``top`` and its commands."""
    takes_value, every = set(), set()
    parsers = [top]
    for action in top._actions:
        if isinstance(action, argparse._SubParsersAction):
            parsers += list(action.choices.values())
    for parser in parsers:
        for action in parser._actions:
            every.update(action.option_strings)
            if action.option_strings and action.nargs != 0:  # nargs 0: a flag (--json, --help)
                takes_value.update(action.option_strings)
    return takes_value, every


def attach_values(argv: list[str], options: tuple[set[str], set[str]]) -> list[str]:
    """``--opt -1e5`` -> ``--opt=-1e5`` for an option that takes a value, when the next token
    starts with '-' and is not an option (argparse takes '-1e5' or '-100:100:3' for an option
    otherwise, and says "expected one argument" instead of what is wrong with the value)."""
    takes_value, every = options
    out: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        following = argv[i + 1] if i + 1 < len(argv) else ""
        if (token in takes_value and following.startswith("-") and following != "--"
                and following.split("=", 1)[0] not in every):
            out.append(f"{token}={following}")
            i += 2
            continue
        out.append(token)
        i += 1
    return out
