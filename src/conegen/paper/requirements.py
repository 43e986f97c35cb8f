"""What the paper's examples need beyond the base install: the ``paper`` extra, read from conegen's
own metadata (pyproject.toml's list), and a one-line error naming what is missing."""

from __future__ import annotations

import re
from importlib import metadata

EXTRA = "paper"
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]*")


class MissingPaperPackages(Exception):
    """Optional packages of the ``paper`` extra are not installed; the message is one line naming them."""


def paper_requirements() -> list[str]:
    """The distribution names of the ``paper`` extra, in pyproject.toml's order."""
    names = []
    for requirement in metadata.requires("conegen") or []:
        specifier, _, marker = requirement.partition(";")
        if re.search(rf"""extra\s*==\s*["']{EXTRA}["']""", marker):
            names.append(_NAME.match(specifier.strip()).group(0))
    return names


def _installed(name: str) -> bool:
    try:
        metadata.distribution(name)
    except metadata.PackageNotFoundError:
        return False
    return True


def require_paper_packages() -> None:
    """Raise ``MissingPaperPackages`` unless every package of the ``paper`` extra is installed."""
    missing = [name for name in paper_requirements() if not _installed(name)]
    if missing:
        raise MissingPaperPackages(f"needs {', '.join(missing)} (pip install 'conegen[{EXTRA}]')")
