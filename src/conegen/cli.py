"""Command line of conegen.

Commands: ``element`` (the matrices of one cone), ``audit`` (the printed appendix
against the derivation), ``report`` (the run report). Errors in the input are
reported in one line on stderr with exit status 2; no traceback reaches the user.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from . import __version__
from .audit import run_audit
from .backend import BackendUnavailable
from .element import Cone, Material, element_matrices
from .report import audit_markdown, run_report


class UsageError(Exception):
    """A bad command-line value; the message names the field."""


def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)


def _audit(args: argparse.Namespace) -> int:
    report = run_audit(with_layouts=not args.no_layouts)
    if args.markdown:
        _write(args.markdown, audit_markdown(report))
    if args.json_out:
        _write(args.json_out, json.dumps(report, indent=1, sort_keys=True) + "\n")
    if args.json:
        print(json.dumps(report, indent=1, sort_keys=True))
    else:
        summary = report["summary"]
        print("audit of the printed appendix: " +
              ", ".join(f"{k.replace('_', '-')} {v}" for k, v in summary.items()))
        for entry in report["entries"]:
            if entry["status"] == "mismatch":
                print(f"  MISMATCH {entry['id']}: {entry.get('problem', '')}")
    return 1 if report["summary"]["mismatch"] else 0


def _report(args: argparse.Namespace) -> int:
    audit = run_audit()
    _write(args.out, run_report(audit))
    _write(args.out.with_name("audit.md"), audit_markdown(audit))
    print(f"wrote {args.out} and {args.out.with_name('audit.md')}")
    return 1 if audit["summary"]["mismatch"] else 0


def _element(args: argparse.Namespace) -> int:
    cones = Cone(ri=args.ri, Ri=args.Ri, rj=args.rj, Rj=args.Rj, length=args.length)
    material = Material(E=args.E, G=args.G, rho=args.rho, shear_factor=args.shear_factor)
    m = element_matrices(cones, material, axial_load=args.axial_load,
                         eccentricity=(args.e_i, args.e_j, args.f_i, args.f_j),
                         backend=args.backend, condense_shear=args.condense_shear)
    matrices = {k: v[0].tolist() for k, v in m.items() if v.ndim == 3}
    vectors = {k: v[0].tolist() for k, v in m.items() if v.ndim == 2}
    if args.json:
        print(json.dumps({"dofs": list(m.dofs), "matrices": matrices, "vectors": vectors}))
    else:
        print("dofs: " + " ".join(m.dofs))
        for name, value in matrices.items():
            print(f"{name}:")
            for row in value:
                print("  " + " ".join(f"{x: .6e}" for x in row))
        for name, value in vectors.items():
            print(f"{name} (per unit Omega^2): " + " ".join(f"{x: .6e}" for x in value))
    return 0


class _Parser(argparse.ArgumentParser):
    """argparse with bad values reported as one line and exit status 2, and no abbreviations."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, allow_abbrev=False, **kwargs)

    def error(self, message: str) -> None:  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: {message}\n")


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from error


DESCRIPTION = """\
Derive, audit and evaluate the conical Timoshenko rotor element of Greenhill,
Bickford & Nelson (1985). Run 'conegen COMMAND --help' for the options of a
command. Bad input exits with status 2 and a one-line message naming the field."""


def parser() -> argparse.ArgumentParser:
    top = _Parser(prog="conegen", description=DESCRIPTION,
                  formatter_class=argparse.RawDescriptionHelpFormatter)
    top.add_argument("--version", action="version", version=f"conegen {__version__}")
    sub = top.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND")
    element = sub.add_parser("element", help="the element matrices of one cone",
                             description="The element matrices of one cone, in the paper's 12-DOF "
                                         "order (or Nelson's 8 with --condense-shear). SI units.")
    for name, helptext in (("--ri", "inner radius at s = 0"), ("--Ri", "outer radius at s = 0"),
                           ("--rj", "inner radius at s = l"), ("--Rj", "outer radius at s = l"),
                           ("--length", "element length"), ("--E", "elastic modulus"),
                           ("--G", "shear modulus"), ("--rho", "density"),
                           ("--shear-factor", "Timoshenko shear factor k")):
        element.add_argument(name, type=_number, required=True, help=helptext)
    element.add_argument("--axial-load", type=_number, default=0.0, help="P, > 0 in tension")
    for name in ("--e-i", "--e-j", "--f-i", "--f-j"):
        element.add_argument(name, type=_number, default=0.0, help="mass-centre eccentricity")
    element.add_argument("--condense-shear", action="store_true", help="Nelson's 8 DOFs")
    element.add_argument("--backend", choices=("numpy", "c", "auto"), default="numpy",
                         help="c: the compiled kernels or an error; auto: C, else NumPy with a warning")
    element.add_argument("--json", action="store_true")
    element.set_defaults(run=_element)
    audit = sub.add_parser("audit", help="hold the printed appendix against the derivation")
    audit.add_argument("--json", action="store_true", help="print the full audit as JSON")
    audit.add_argument("--markdown", type=Path, help="also write the audit as Markdown")
    audit.add_argument("--json-out", type=Path, help="also write the audit JSON to a file")
    audit.add_argument("--no-layouts", action="store_true", help="skip the DOF layout scoring")
    audit.set_defaults(run=_audit)
    report = sub.add_parser("report", help="write the run report (Markdown)")
    report.add_argument("--out", type=Path, default=Path("build/report/report.md"))
    report.set_defaults(run=_report)
    return top


def _numeric_options(top: argparse.ArgumentParser) -> set[str]:
    """Option strings, of every command, that take a number."""
    options = set()
    for action in top._actions:
        for command in getattr(action, "choices", None) or {}:
            if isinstance(action, argparse._SubParsersAction):
                for inner in action.choices[command]._actions:
                    if inner.type is _number:
                        options.update(inner.option_strings)
    return options


def _attach_negative_numbers(argv: list[str], options: set[str]) -> list[str]:
    """``--opt -1e5`` -> ``--opt=-1e5``: argparse takes '-1e5' for an option otherwise."""
    out: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        if token in options and i + 1 < len(argv) and argv[i + 1].startswith("-"):
            try:
                float(argv[i + 1])
            except ValueError:
                pass
            else:
                out.append(f"{token}={argv[i + 1]}")
                i += 2
                continue
        out.append(token)
        i += 1
    return out


def main(argv: list[str] | None = None) -> int:
    top = parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    args = top.parse_args(_attach_negative_numbers(argv, _numeric_options(top)))
    try:
        return args.run(args)
    except BrokenPipeError:
        return 0
    except KeyboardInterrupt:
        print(f"conegen {args.command}: interrupted", file=sys.stderr)
        return 130
    except (UsageError, ValueError, TypeError, OSError, BackendUnavailable) as error:
        print(f"conegen {args.command}: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
