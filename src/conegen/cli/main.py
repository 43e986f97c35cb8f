"""The entry point of the command line (``conegen``, ``python -m conegen``).

Commands: ``element``, ``audit``, ``report`` (``commands``) and the rotor commands on a TOML
model file (``rotor``). Bad input (a value, a model file, a missing optional package) is one
line on stderr with exit status 2; a failed computation is one line with exit status 1
(``CONEGEN_DEBUG=1`` shows its traceback); no traceback reaches the user otherwise.
"""

from __future__ import annotations

import argparse
import os
import sys

from .. import __version__
from ..element import BackendUnavailable
from . import commands, rotor
from .arguments import Parser, UsageError, attach_negative_values, numeric_options

DESCRIPTION = """\
Derive, audit and evaluate the conical Timoshenko rotor element of Greenhill,
Bickford & Nelson (1985). Run 'conegen COMMAND --help' for the options of a
command. Bad input exits with status 2 and a one-line message naming the field."""


def parser() -> argparse.ArgumentParser:
    """The parser of every command."""
    top = Parser(prog="conegen", description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    top.add_argument("--version", action="version", version=f"conegen {__version__}")
    sub = top.add_subparsers(dest="command", required=True, parser_class=Parser, metavar="COMMAND")
    commands.add_commands(sub)
    rotor.add_commands(sub)
    return top


def main(argv: list[str] | None = None) -> int:
    """Run one command on ``argv`` (default ``sys.argv[1:]``); its exit status."""
    top = parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    args = top.parse_args(attach_negative_values(argv, numeric_options(top)))
    try:
        return args.run(args)
    except BrokenPipeError:
        return 0
    except KeyboardInterrupt:
        print(f"conegen {args.command}: interrupted", file=sys.stderr)
        return 130
    except (UsageError, ValueError, TypeError, OSError, BackendUnavailable) as error:
        print(f"conegen {args.command}: {_one_line(error)}", file=sys.stderr)
        return 2
    except Exception as error:  # a failed computation: one line, no traceback (unless asked for)
        if os.environ.get("CONEGEN_DEBUG"):
            raise
        print(f"conegen {args.command}: failed: {type(error).__name__}: {_one_line(error)}", file=sys.stderr)
        return 1


def _one_line(error: BaseException) -> str:
    return " ".join(str(error).split()) or type(error).__name__
