"""Command line of conegen.

Commands: ``element`` (the matrices of one cone), ``audit`` (the printed appendix
against the derivation), ``report`` (the run report), and the rotor commands on a
TOML model file (``conegen.model_file``): ``modes``, ``campbell``, ``unbalance``,
``stability``, ``static`` and ``export``. Speeds are given in rev/min on the command
line (``--speeds START:STOP:COUNT``). Errors in the input are reported in one line on
stderr with exit status 2; no traceback reaches the user.
"""

from __future__ import annotations

import argparse
import inspect
import json
import math
import os
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from . import __version__
from .backend import BackendUnavailable
from .element import Cone, Material, element_matrices
from .files import write_atomic
from .plots import PlotUnavailable


class UsageError(Exception):
    """A bad command-line value; the message names the field."""


def _audit(args: argparse.Namespace) -> int:
    from .audit import run_audit  # the audit (and its transcriptions) only where it runs
    from .audit.markdown import audit_markdown

    report = run_audit(with_layouts=not args.no_layouts)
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
    from .paper.requirements import MissingPaperPackages, require_paper_packages

    try:
        require_paper_packages()
    except MissingPaperPackages as error:
        raise UsageError(str(error)) from None
    from .paper import report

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

# --- rotor commands ---------------------------------------------------------------------------

from .units import RPM


def _analysis():
    try:
        from . import analysis
    except ImportError as error:
        raise UsageError(f"the analysis layer is not available ({error})") from None
    return analysis


def _system(args: argparse.Namespace):
    """The assembled model; with ``--plot``, matplotlib is checked first (before any sweep)."""
    from .model_file import load_rotor
    from .system import assemble

    if getattr(args, "plot", None):
        from .plots import available

        available()
    return assemble(load_rotor(args.model))


class _Progress:
    """A progress display on stderr while a sweep runs, only when stderr is a terminal:
    tqdm if installed, else a plain counter ending in a carriage return."""

    def __init__(self, label: str, total: int) -> None:
        self.label, self.total = label, total
        self.active = sys.stderr.isatty() and total > 1
        self.bar = None
        if self.active:
            try:
                from tqdm import tqdm
            except ImportError:
                pass
            else:
                self.bar = tqdm(total=total, desc=label, unit="speed", file=sys.stderr, leave=False)

    def __call__(self, i: int, total: int | None = None) -> None:
        """``i`` of ``total`` speeds done (the ``progress(i, total)`` of ``analysis``)."""
        if not self.active:
            return
        total = total or self.total
        done = max(0, min(int(i), total))
        if self.bar is not None:
            self.bar.total = total
            self.bar.n = done
            self.bar.refresh()
        else:
            sys.stderr.write(f"\r{self.label}: {done}/{total}")
            sys.stderr.flush()

    def __enter__(self) -> _Progress:
        return self

    def __exit__(self, *exc) -> None:
        if not self.active:
            return
        if self.bar is not None:
            self.bar.close()
        else:
            sys.stderr.write("\r" + " " * (len(self.label) + 24) + "\r")
            sys.stderr.flush()

    @property
    def callback(self):
        return self if self.active else None


def _accepts(function, name: str) -> bool:
    try:
        return name in inspect.signature(function).parameters
    except (TypeError, ValueError):
        return False


def _float(x) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def _mode_json(mode) -> dict:
    eigenvalue = complex(mode.eigenvalue)
    return {"frequency_hz": _float(mode.frequency_hz), "whirl": str(mode.whirl), "log_dec": _float(mode.log_dec),
            "damping_ratio": _float(mode.damping_ratio),
            "eigenvalue": {"real": _float(eigenvalue.real), "imag": _float(eigenvalue.imag)}}


def _floats(values) -> list:
    """Numbers for JSON: NaN and infinities (an undamped resonance hit exactly) become null."""
    return [_float(x) for x in np.asarray(values, dtype=float).ravel()]


def _print_json(data) -> None:
    print(json.dumps(data, allow_nan=False))


def _plot(function, *args) -> None:
    from . import plots

    path = getattr(plots, function)(*args)
    print(f"wrote {path}", file=sys.stderr)


def _modes(args: argparse.Namespace) -> int:
    system = _system(args)
    result = _analysis().modes(system, args.speed * RPM, k=args.modes)
    modes = list(result.modes)
    if args.plot:
        if not 0 <= args.plot_mode < len(modes):
            raise UsageError(f"--plot-mode {args.plot_mode}: out of range (0..{len(modes) - 1})")
        _plot("plot_mode_shape", system, modes[args.plot_mode], args.plot)
    if args.json:
        _print_json({"speed_rpm": args.speed, "solver": str(result.solver), "modes": [_mode_json(m) for m in modes]})
        return 0
    print(f"{system.rotor.name}: {len(modes)} modes at {args.speed:g} rev/min ({result.solver})")
    print(f"{'#':>3} {'frequency (Hz)':>15} {'whirl':>9} {'log dec':>11} {'damping ratio':>14}")
    for i, mode in enumerate(modes):
        print(f"{i:>3} {mode.frequency_hz:15.4f} {mode.whirl:>9} {mode.log_dec:11.4g} {mode.damping_ratio:14.4g}")
    return 0


def _campbell_table(result, count: int) -> list[list[dict]]:
    """Per speed: the lowest ``count`` underdamped modes in ascending damped frequency."""
    frequency = np.asarray(result.frequency_hz, dtype=float)
    log_dec = np.asarray(result.log_dec, dtype=float)
    whirl = np.asarray(result.whirl, dtype=object)
    table = []
    for s in range(frequency.shape[0]):
        keep = [k for k in np.argsort(frequency[s], kind="stable")
                if math.isfinite(frequency[s, k]) and frequency[s, k] > 0][:count]
        table.append([{"frequency_hz": float(frequency[s, k]), "whirl": str(whirl[s, k]),
                       "log_dec": _float(log_dec[s, k])} for k in keep])
    return table


def _campbell(args: argparse.Namespace) -> int:
    analysis = _analysis()
    system = _system(args)
    speeds = args.speeds * RPM
    with _Progress("campbell", len(speeds)) as progress:
        result = analysis.campbell(system, speeds, k=args.modes, orders=tuple(args.order or (1.0,)),
                                   progress=progress.callback)
    if args.plot:
        _plot("plot_campbell", result, args.plot)
    table = _campbell_table(result, args.modes)
    critical = [{"speed_rpm": float(c.speed) / RPM, "order": float(c.order), "mode": int(c.mode),
                 "frequency_hz": float(c.frequency_hz), "whirl": str(c.whirl)} for c in result.critical_speeds]
    if args.json:
        _print_json({"speed_rpm": [float(x) for x in args.speeds], "modes": table,
                     "critical_speeds_rpm": [c["speed_rpm"] for c in critical], "critical_speeds": critical})
        return 0
    print(f"{system.rotor.name}: damped natural frequencies (Hz; f forward, b backward, m mixed whirl)")
    for rpm, modes in zip(args.speeds, table):
        print(f"{rpm:10.1f} rpm: " + " ".join(f"{m['frequency_hz']:9.3f}{m['whirl'][0]}" for m in modes))
    for c in critical:
        print(f"critical speed {c['speed_rpm']:.1f} rpm: order {c['order']:g}, mode {c['mode']}, "
              f"{c['frequency_hz']:.3f} Hz, {c['whirl']}")
    return 0


_RESPONSE_FIELDS = ("v", "w", "v_amplitude", "v_phase_deg", "w_amplitude", "w_phase_deg", "major_axis")


def _response(analysis, system, speeds: np.ndarray, nodes: list[int]):
    """``unbalance_response`` over the sweep, speed by speed when a progress display is shown
    and the analysis takes no progress callback (the speeds are independent)."""
    with _Progress("unbalance", len(speeds)) as progress:
        if progress.callback is None:
            return analysis.unbalance_response(system, speeds, nodes)
        if _accepts(analysis.unbalance_response, "progress"):
            return analysis.unbalance_response(system, speeds, nodes, progress=progress.callback)
        parts = []
        for i, speed in enumerate(speeds):
            parts.append(analysis.unbalance_response(system, speeds[i:i + 1], nodes))
            progress(i + 1, len(speeds))
    fields = {key: np.concatenate([np.asarray(getattr(p, key)) for p in parts]) for key in _RESPONSE_FIELDS}
    return SimpleNamespace(speeds=speeds, nodes=tuple(nodes), **fields)


def _counted_stability(analysis, system, speeds: np.ndarray, k: int, progress: _Progress):
    """``analysis.stability`` with a progress display though it takes no callback: it solves
    ``analysis.modes`` once per sampled speed (then a few more times refining the onset),
    so the calls of ``modes`` are counted while it runs (terminal display only)."""
    solve = analysis.modes
    calls = 0

    def counted(*a, **kw):
        nonlocal calls
        result = solve(*a, **kw)
        calls += 1
        progress(min(calls, len(speeds)), len(speeds))
        return result

    analysis.modes = counted
    try:
        return analysis.stability(system, speeds, k=k)
    finally:
        analysis.modes = solve


def _check_nodes(system, nodes: list[int]) -> None:
    last = system.rotor.n_nodes - 1
    for node in nodes:
        if not 0 <= node <= last:
            raise UsageError(f"--node {node}: out of range (0..{last})")


def _unbalance(args: argparse.Namespace) -> int:
    analysis = _analysis()
    system = _system(args)
    _check_nodes(system, args.node)
    speeds = args.speeds * RPM
    result = _response(analysis, system, speeds, list(args.node))
    if args.plot:
        _plot("plot_unbalance_response", result, args.plot)
    arrays = {key: np.asarray(getattr(result, key), dtype=float)
              for key in ("v_amplitude", "v_phase_deg", "w_amplitude", "w_phase_deg", "major_axis")}
    nodes = []
    for j, node in enumerate(args.node):
        nodes.append({"node": node, "v_amplitude_m": _floats(arrays["v_amplitude"][:, j]),
                      "v_phase_deg": _floats(arrays["v_phase_deg"][:, j]),
                      "w_amplitude_m": _floats(arrays["w_amplitude"][:, j]),
                      "w_phase_deg": _floats(arrays["w_phase_deg"][:, j]),
                      "major_axis_m": _floats(arrays["major_axis"][:, j])})
    if args.json:
        _print_json({"speed_rpm": [float(x) for x in args.speeds], "nodes": nodes})
        return 0
    print(f"{system.rotor.name}: unbalance response (amplitude m, phase deg)")
    for entry in nodes:
        print(f"node {entry['node']}:")
        print(f"  {'rpm':>10} {'|v|':>11} {'phase v':>8} {'|w|':>11} {'phase w':>8} {'major':>11}")
        for i, rpm in enumerate(args.speeds):
            print(f"  {rpm:10.1f} {entry['v_amplitude_m'][i]:11.4e} {entry['v_phase_deg'][i]:8.1f} "
                  f"{entry['w_amplitude_m'][i]:11.4e} {entry['w_phase_deg'][i]:8.1f} {entry['major_axis_m'][i]:11.4e}")
    return 0


def _stability(args: argparse.Namespace) -> int:
    analysis = _analysis()
    system = _system(args)
    speeds = args.speeds * RPM
    with _Progress("stability", len(speeds)) as progress:
        if progress.callback is None:
            result = analysis.stability(system, speeds, k=args.modes)
        elif _accepts(analysis.stability, "progress"):
            result = analysis.stability(system, speeds, k=args.modes, progress=progress.callback)
        else:
            result = _counted_stability(analysis, system, speeds, args.modes, progress)
    if args.plot:
        _plot("plot_stability", result, args.plot, speeds)
    onset = None if result.onset_speed is None else float(result.onset_speed) / RPM
    mode = None if result.mode is None else _mode_json(result.mode)
    log_dec = np.asarray(result.log_dec, dtype=float)
    least = np.nanmin(log_dec, axis=1) if log_dec.ndim == 2 else log_dec
    if args.json:
        _print_json({"onset_rpm": onset, "mode": mode, "speed_rpm": [float(x) for x in args.speeds],
                     "min_log_dec": [_float(x) for x in least]})
        return 0
    if onset is None:
        print(f"{system.rotor.name}: stable from {args.speeds[0]:g} to {args.speeds[-1]:g} rev/min "
              f"(least log dec {np.nanmin(least):.4g})")
    else:
        print(f"{system.rotor.name}: onset of instability at {onset:.1f} rev/min"
              + (f": {mode['frequency_hz']:.3f} Hz, {mode['whirl']} whirl" if mode else ""))
    return 0


def _static(args: argparse.Namespace) -> int:
    system = _system(args)
    result = _analysis().static_deflection(system, gravity=(args.gravity_v, args.gravity_w), speed=args.speed * RPM)
    displacement = np.asarray(result.displacement, dtype=float)
    if displacement.shape[0] != system.n_dofs:
        displacement = system.expand(displacement)
    x = system.rotor.node_positions
    nodes = [{"node": n, "position_m": float(x[n]),
              **{f"{k}_{'m' if k in ('v', 'w') else 'rad'}": float(displacement[system.dofs.index(n, k)])
                 for k in ("v", "w", "B", "Gamma")}} for n in range(system.rotor.n_nodes)]
    reactions = [{"label": str(label), "node": int(node), "force_v_N": float(fv), "force_w_N": float(fw)}
                 for label, node, fv, fw in result.reactions]
    if args.json:
        _print_json({"gravity_m_s2": [args.gravity_v, args.gravity_w], "speed_rpm": args.speed,
                     "nodes": nodes, "reactions": reactions})
        return 0
    print(f"{system.rotor.name}: static deflection under gravity ({args.gravity_v:g}, {args.gravity_w:g}) m/s^2")
    print(f"{'node':>5} {'x (m)':>8} {'v (m)':>12} {'w (m)':>12} {'B (rad)':>12} {'Gamma (rad)':>12}")
    for n in nodes:
        print(f"{n['node']:>5} {n['position_m']:8.4f} {n['v_m']:12.4e} {n['w_m']:12.4e} {n['B_rad']:12.4e} "
              f"{n['Gamma_rad']:12.4e}")
    print("reactions (N):")
    for r in reactions:
        print(f"  node {r['node']:>3}: v {r['force_v_N']:12.4f}  w {r['force_w_N']:12.4f}  ({r['label']})")
    return 0


def _export(args: argparse.Namespace) -> int:
    from .export import export_matrices

    written = export_matrices(_system(args), args.out, format=args.format)
    print(f"wrote {len(written)} files to {args.out}: " + ", ".join(p.name for p in written))
    return 0


def _rotor_commands(sub) -> None:
    def command(name: str, helptext: str, run, description: str):
        p = sub.add_parser(name, help=helptext, description=description + " SI units in the model file "
                           "(conegen.model_file documents the schema); speeds in rev/min.")
        p.add_argument("model", type=Path, metavar="MODEL", help="the rotor model (TOML)")
        p.set_defaults(run=run, rotor_command=True)
        return p

    speeds_help = "START:STOP:COUNT, rev/min (COUNT equally spaced speeds, both ends included)"
    modes = command("modes", "natural frequencies and modes at one speed", _modes,
                    "Damped natural frequencies, whirl and logarithmic decrements at one speed.")
    modes.add_argument("--speed", type=_finite, required=True, metavar="RPM", help="spin speed, rev/min")
    modes.add_argument("--modes", type=_positive_integer, default=12, metavar="K", help="number of modes (12)")
    modes.add_argument("--json", action="store_true")
    modes.add_argument("--plot", type=_png, metavar="FILE.png", help="also plot a mode shape (PNG)")
    modes.add_argument("--plot-mode", type=_integer, default=0, metavar="I",
                       help="the mode plotted by --plot, from 0 (default 0, the lowest)")
    campbell = command("campbell", "Campbell diagram over a speed range", _campbell,
                       "Damped natural frequencies against speed, the whirl of each mode, and the "
                       "critical speeds where excitation orders cross them.")
    campbell.add_argument("--speeds", type=_speed_range, required=True, help=speeds_help)
    campbell.add_argument("--modes", type=_positive_integer, default=12, metavar="K",
                          help="number of modes per speed (12)")
    campbell.add_argument("--order", type=_finite, action="append", metavar="X",
                          help="excitation order (repeatable; default 1)")
    campbell.add_argument("--json", action="store_true")
    campbell.add_argument("--plot", type=_png, metavar="FILE.png", help="also write the diagram (PNG)")
    unbalance = command("unbalance", "unbalance response over a speed range", _unbalance,
                        "Steady response to the model's unbalances at nodes, against speed.")
    unbalance.add_argument("--speeds", type=_speed_range, required=True, help=speeds_help)
    unbalance.add_argument("--node", type=_integer, action="append", required=True, metavar="N",
                           help="a node whose response is reported (repeatable)")
    unbalance.add_argument("--json", action="store_true")
    unbalance.add_argument("--plot", type=_png, metavar="FILE.png", help="also write the Bode plots (PNG)")
    stability = command("stability", "onset speed of instability over a speed range", _stability,
                        "The lowest speed of the range at which a mode has a negative logarithmic decrement.")
    stability.add_argument("--speeds", type=_speed_range, required=True, help=speeds_help)
    stability.add_argument("--modes", type=_positive_integer, default=12, metavar="K",
                           help="number of modes checked per speed (12)")
    stability.add_argument("--json", action="store_true")
    stability.add_argument("--plot", type=_png, metavar="FILE.png", help="also plot the log decrements (PNG)")
    static = command("static", "static deflection under gravity and the support reactions", _static,
                     "Displacements per node and reactions of bearings and supports under gravity.")
    static.add_argument("--gravity-v", type=_finite, default=-9.80665, metavar="G",
                        help="gravity along v, m/s^2 (default -9.80665)")
    static.add_argument("--gravity-w", type=_finite, default=0.0, metavar="G", help="gravity along w (default 0)")
    static.add_argument("--speed", type=_finite, default=0.0, metavar="RPM",
                        help="speed for speed-dependent bearings (default 0)")
    static.add_argument("--json", action="store_true")
    export = command("export", "write the global matrices (npz or MatrixMarket) and the DOF table", _export,
                     "M, C, K, G, KC, KA on the full DOF set, dofs.csv and free.csv (conegen.export).")
    export.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory")
    export.add_argument("--format", choices=("npz", "mtx"), default="npz")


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


def _finite(text: str) -> float:
    value = _number(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from error


def _positive_integer(text: str) -> int:
    value = _integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1: {text!r}")
    return value


def _png(text: str) -> Path:
    if not text.lower().endswith(".png"):
        raise argparse.ArgumentTypeError(f"plots are written as PNG: a .png file name, got {text!r}")
    return Path(text)


def _speed_range(text: str) -> np.ndarray:
    """START:STOP:COUNT in rev/min -> COUNT speeds (rev/min), START to STOP inclusive."""
    parts = text.split(":")
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected START:STOP:COUNT (rev/min), got {text!r}")
    try:
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"expected START:STOP:COUNT (numbers, COUNT an integer), "
                                         f"got {text!r}") from error
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise argparse.ArgumentTypeError(f"START and STOP must be finite, got {text!r}")
    if start < 0 or stop < 0:
        raise argparse.ArgumentTypeError(f"speeds must be >= 0 rev/min, got {text!r}")
    if count < 1 or (count == 1 and start != stop):
        raise argparse.ArgumentTypeError(f"COUNT must be >= 2 (or 1 with START = STOP), got {text!r}")
    if stop < start:
        raise argparse.ArgumentTypeError(f"STOP must be >= START, got {text!r}")
    return np.linspace(start, stop, count)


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
    report = sub.add_parser("report", help="run the paper's examples and the audit, write the report folder")
    report.add_argument("--out", type=Path, default=Path("build/report"),
                        help="the folder: report.md, report.html, results.json, audit.md, figures")
    report.add_argument("--cache", type=Path, default=Path("build/cache"),
                        help="cache of the elasticity solves (keyed by their inputs and solver version)")
    report.add_argument("--recompute", action="store_true", help="recompute the cached elasticity solves")
    report.set_defaults(run=_report)
    _rotor_commands(sub)
    return top


def _numeric_options(top: argparse.ArgumentParser) -> set[str]:
    """Option strings, of every command, that take a number."""
    options = set()
    for action in top._actions:
        for command in getattr(action, "choices", None) or {}:
            if isinstance(action, argparse._SubParsersAction):
                for inner in action.choices[command]._actions:
                    if inner.type in (_number, _finite):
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
    except (UsageError, ValueError, TypeError, OSError, BackendUnavailable, PlotUnavailable) as error:
        print(f"conegen {args.command}: {_one_line(error)}", file=sys.stderr)
        return 2
    except Exception as error:  # the rotor commands: a failed computation is one line, never a traceback
        if not getattr(args, "rotor_command", False) or os.environ.get("CONEGEN_DEBUG"):
            raise
        print(f"conegen {args.command}: failed: {type(error).__name__}: {_one_line(error)}", file=sys.stderr)
        return 1


def _one_line(error: BaseException) -> str:
    return " ".join(str(error).split()) or type(error).__name__


if __name__ == "__main__":
    sys.exit(main())
