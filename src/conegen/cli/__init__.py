"""Command line of conegen: ``main`` (the entry point), ``arguments`` (the parser and value
types), ``commands`` (element, audit, report), ``rotor`` (the six rotor commands),
``progress`` (the sweep's progress display)."""

from .main import main, parser

__all__ = ["main", "parser"]
