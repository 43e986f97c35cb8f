"""The commands on the element and the paper: ``element`` (the matrices of one cone),
``audit`` (the printed appendix against the derivation), ``report`` (the run report)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..element import Cone, Material, element_matrices
from ..files import write_atomic
from .arguments import UsageError, number
from .progress import Progress


def _audit(args: argparse.Namespace) -> int:
    with Progress("audit", None, unit="step") as progress:  # from the imports to the files written
        from ..audit import (
            run_audit,  # the audit (and its transcriptions) only where it runs
        )
        from ..audit.markdown import audit_markdown

        report = run_audit(with_layouts=not args.no_layouts, progress=progress.callback)
        if args.markdown:
            write_atomic(args.markdown, audit_markdown(report))
        if args.json_out:
            write_atomic(args.json_out, report.to_json())
    if args.json:
        print(report.to_json(), end="")
    else:
        print("audit of the printed appendix: " +
              ", ".join(f"{k.replace('_', '-')} {v}" for k, v in report.summary.to_dict().items()))
        for entry in report.mismatches:
            print(f"  MISMATCH {entry.id}: {entry.problem}")
    return 1 if report.summary.mismatch else 0


def _report(args: argparse.Namespace) -> int:
    from ..paper.requirements import MissingPaperPackages, require_paper_packages

    try:
        require_paper_packages()
    except MissingPaperPackages as error:
        raise UsageError(str(error)) from None
    from ..paper import report

    results = report.write(args.out, cache=args.cache, recompute=args.recompute)
    print(f"wrote {args.out}: report.md, report.html, results.json, audit.json, audit.md and the figures")
    return 1 if results.audit.summary.mismatch else 0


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


def add_commands(sub) -> None:
    """The parsers of ``element``, ``audit`` and ``report`` on the subcommands ``sub``."""
    element = sub.add_parser("element", help="the element matrices of one cone",
                             description="The element matrices of one cone, in the paper's 12-DOF "
                                         "order (or Nelson's 8 with --condense-shear). SI units.")
    for name, helptext in (("--ri", "inner radius at s = 0"), ("--Ri", "outer radius at s = 0"),
                           ("--rj", "inner radius at s = l"), ("--Rj", "outer radius at s = l"),
                           ("--length", "element length"), ("--E", "elastic modulus"),
                           ("--G", "shear modulus"), ("--rho", "density"),
                           ("--shear-factor", "Timoshenko shear factor k")):
        element.add_argument(name, type=number, required=True, help=helptext)
    element.add_argument("--axial-load", type=number, default=0.0, help="P, > 0 in tension")
    for name in ("--e-i", "--e-j", "--f-i", "--f-j"):
        element.add_argument(name, type=number, default=0.0, help="mass-centre eccentricity")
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
    report = sub.add_parser("report", help="run the paper's examples and the audit, write the report folder")
    report.add_argument("--out", type=Path, default=Path("build/report"),
                        help="the folder: report.md, report.html, results.json, audit.md, figures")
    report.add_argument("--cache", type=Path, default=Path("build/cache"),
                        help="cache of the elasticity solves (keyed by their inputs and solver version)")
    report.add_argument("--recompute", action="store_true", help="recompute the cached elasticity solves")
    report.set_defaults(run=_report)
