"""The main job's report (``make``, ``conegen report``): the paper's three numerical examples
reproduced against references built without the element, and the audit, written to one
folder as ``report.md``, ``report.html`` (self-contained: figures embedded), the PNG
figures, ``results.json`` (every number the report shows), and the audit's ``audit.json``
(``AuditReport.to_dict()``) and ``audit.md``: the one writer of the folder, from one run
of the audit.

Stages, each a module with one job: ``conegen.audit`` (the printed appendix against the
derivation), ``chimney`` (Example 1, Table 1, against ``spectral``), ``stepped`` (Example 2,
Table 2, Figs 5-7, 9, 10), ``elasticity`` (Example 3, Fig. 8, against scikit-fem); this
module only runs them, reports progress, and lays out what they return. The prose quotes
what the paper says (from the OCR of its odd pages, ``SEED``) and states every number from
the results, never typed in.
"""

from __future__ import annotations

import base64
import json
import math
import re
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..audit import AuditReport, run_audit
from ..audit.markdown import audit_markdown, audit_summary_markdown
from ..element.coefficients import load_tables, raw_tables
from ..files import write_atomic
from . import chimney, elasticity, stepped

#: Lengths (m) of the cones of Examples 2 and 3 (the paper does not give its length).
STEPPED_LENGTHS = stepped.LENGTHS
ELASTICITY_LENGTHS = (stepped.DEFAULT_LENGTH, 0.05)
#: Lengths (m) at which the 0-degree cone (the tube) of Example 3 is also solved: how its deviation varies with L.
TUBE_LENGTHS = (0.025, 0.05, 0.1, 0.2, 0.4)
FIGURES = {"chimney": "table1_convergence.png", "fig8": "fig8_elasticity.png",
           "fig8_convergence": "fig8_mesh_convergence.png", "lengths": "figs5-10_lengths.png"}
#: Progress lines: the audit, the three examples, writing.
STAGES = 5


class Progress:
    """One line on stderr per stage (always: make's output is often a log), with the elapsed time."""

    def __init__(self, total: int, stream=None) -> None:
        self.total, self.done, self.start = total, 0, time.perf_counter()
        self.stream = stream if stream is not None else sys.stderr

    def stage(self, text: str) -> None:
        self.done += 1
        elapsed = time.perf_counter() - self.start
        self.stream.write(f"[report {self.done}/{self.total} {elapsed:6.1f} s] {text}\n")
        self.stream.flush()

    def note(self, text: str) -> None:
        self.stream.write(f"               {text}\n")
        self.stream.flush()


def _json_ready(value):
    """Floats (NaN as null), lists and dicts for ``json.dumps``."""
    if isinstance(value, dict):
        return {str(k): _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    if isinstance(value, np.ndarray):
        return _json_ready(value.tolist())
    if isinstance(value, (np.floating, float)):
        return None if math.isnan(value) else float(value)
    if isinstance(value, np.integer):
        return int(value)
    return value


# --------------------------------------------------------------------------- running the examples

@dataclass(frozen=True)
class Results:
    """What the report shows: the audit, Example 1, Example 2 at every length and at the default one,
    Example 3 at each of ``ELASTICITY_LENGTHS`` and its 0-degree cone at each of ``TUBE_LENGTHS``."""

    audit: AuditReport
    chimney: chimney.ChimneyStudy
    stepped: tuple[stepped.SteppedResult, ...]
    stepped_default: stepped.SteppedResult
    elasticity: tuple[elasticity.ElasticityComparison, ...]
    tubes: tuple[elasticity.ElasticityComparison, ...]


def run(out: Path, *, cache: Path, recompute: bool = False, progress: Progress | None = None,
        elasticity_options: dict | None = None) -> Results:
    """Run the audit and the three examples, write the figures into ``out``; the results.
    ``elasticity_options`` go to ``elasticity.study`` (e.g. a coarser ``mesh`` for tests)."""
    progress = progress if progress is not None else Progress(STAGES)
    out.mkdir(parents=True, exist_ok=True)
    progress.stage("audit of the printed appendix")
    audit = run_audit()
    progress.stage("Example 1: tapered chimney (Table 1) against the Chebyshev reference")
    chimney_study = chimney.study()
    chimney.figure(chimney_study, out / FIGURES["chimney"])
    progress.stage(f"Example 2: stepped cylinders vs one cone, L = {', '.join(f'{L:g}' for L in STEPPED_LENGTHS)} m")
    stepped_results = stepped.stepped_lengths(STEPPED_LENGTHS)
    default = next(r for r in stepped_results if r.length_m == stepped.DEFAULT_LENGTH)
    stepped.plot_figures(default, out)
    stepped.plot_lengths(stepped_results, out / FIGURES["lengths"])
    progress.stage("Example 3: one beam element vs 3D elasticity (scikit-fem), "
                   f"L = {', '.join(f'{L:g}' for L in ELASTICITY_LENGTHS)} m; the tube also at "
                   f"{', '.join(f'{L:g}' for L in TUBE_LENGTHS if L not in ELASTICITY_LENGTHS)} m")
    options = {"cache": cache / "elasticity", "progress": progress.note, **(elasticity_options or {})}
    elastic = tuple(elasticity.study(length, recompute=recompute, **options) for length in ELASTICITY_LENGTHS)
    tubes = tuple(elasticity.study(length, (0.0,), recompute=recompute and length not in ELASTICITY_LENGTHS,
                                   **options) for length in TUBE_LENGTHS)
    elasticity.figure(elastic[0], out / FIGURES["fig8"])
    elasticity.convergence_figure(elastic[0], out / FIGURES["fig8_convergence"])
    return Results(audit=audit, chimney=chimney_study, stepped=stepped_results, stepped_default=default,
                   elasticity=elastic, tubes=tubes)


def results_json(results: Results) -> dict:
    """``results.json``: every number the report shows (the schema of the report's issue, plus
    the other lengths, the audit summary and the references' own accuracy)."""
    stepped_default = json.loads(results.stepped_default.to_json())
    stepped_default["lengths"] = [json.loads(r.to_json()) for r in results.stepped]
    elastic = [r.to_json() for r in results.elasticity]
    generated = [{"matrix": name, "title": table.title, "constant": table.constant, "l_power": table.l_power,
                  "denominator": table.denominator, "nonzero_entries": len(table.entries)}
                 for name, table in load_tables().items()]
    return _json_ready({
        "generated": generated,
        "chimney": results.chimney.to_json(),
        "stepped_cylinders": stepped_default,
        "elasticity": {**elastic[0], "lengths": elastic, "tubes": [r.to_json() for r in results.tubes]},
        "audit": results.audit.counts_dict(),
    })


# --------------------------------------------------------------------------- the document

SEED = {
    "example1": ("Using five, ten, and twenty conical elements, the results from [6] and those obtained "
                 "from the present formulation are compared in Table 1 for the first ten modes. As the "
                 "results indicate, the comparison is quite good, with the present formulation "
                 "frequencies, in general, slightly higher than those obtained in [6]. [...] the "
                 "frequencies obtained with the present formulation are practically identical to those "
                 "presented in [5], being consistently larger by a maximum of .35 percent."),
    "example2": ("the stiffness and natural frequencies were evaluated for a cantilevered cone using from "
                 "one to eight steps, referred to as subelements [...] Cone angles investigated were 0, 15, "
                 "30, 45, and 60 degrees, with the thickness of the cones adjusted for angle, holding the "
                 "normal thickness to 1.0 cm and the mean radius at the fixed end to 2.0 cm. [...] Note "
                 "that for zero cone angle, the conical element degenerates to a cylindrical formulation "
                 "[...] In Figs. 5, 6, and 7, the ratio of the stiffness term for the stepped cylinder "
                 "(Ksc) to the conical element (Kc) is displayed for up to eight subelements."),
    "example3": ("Fig. 8 Single beam element versus finite element elasticity stiffness comparison "
                 "(the caption; the axes read STIFFNESS RATIO against CONE ANGLE, DEGREES, 15 to 75; "
                 "the text of this example is on a page the OCR lacks)."),
}


def _relative(x: float) -> str:
    return f"{x:+.1e}"


def _chimney_section(study: chimney.ChimneyStudy, image: Callable[[str], str]) -> list[str]:
    geometry = study.geometry
    nodal, condensed = study.relative_error["nodal"], study.relative_error["condensed"]
    elements = list(study.elements)
    at = {n: elements.index(n) for n in (5, 10, 20) if n in elements}
    orders = {form: np.nanmedian(study.fitted_order[form]) for form in ("nodal", "condensed")}
    positive = all(np.all(study.relative_error[f] > 0) for f in ("nodal", "condensed"))
    out = ["## Example 1: the tapered chimney (Table 1)", "",
           f"**What the paper reports.** \"{SEED['example1']}\"", "",
           "**What we could compute.** The chimney of Thomas, Wilson & Wilson (1973) is not in the "
           "available text of the paper (Table 1 is on a missing page) and was not found in the sources "
           f"searched. We use a **substitute** ({geometry.source.removeprefix('substitute: ')}): L = {geometry.L:g} m, outer/inner radius "
           f"{geometry.ro0:g}/{geometry.ri0:g} m at the clamped base and {geometry.roL:g}/{geometry.riL:g} m "
           f"at the free top, E = {geometry.E:.3g} Pa, G = {geometry.G:.3g} Pa, rho = {geometry.rho:g} kg/m^3, "
           f"shear factor {geometry.shear_factor:.4f}. So neither the table below nor its numbers are the "
           "paper's; what it shows is how the element converges on a chimney-like cone.", "",
           "**Reference without the element.** The Timoshenko equations of the tapered hollow beam "
           "(A quadratic and I quartic in x, the paper's equations (3), (4)) solved by Chebyshev "
           f"collocation (`conegen.paper.spectral`, {study.reference_points} intervals; doubling them "
           f"changes no frequency by more than {study.reference_change:.1e} relative). It reproduces the "
           "uniform Timoshenko cantilever's frequency equation and the Bessel-function solution of a "
           "tapered Euler-Bernoulli cantilever (tests/paper/test_paper_chimney.py).", "",
           "### Table 1 (substitute chimney), nodal shear coordinates (the default)", "",
           chimney.table_markdown(study, "nodal"), "",
           "### Table 1 (substitute chimney), condensed shear (Nelson's 8 DOFs, as ROSS)", "",
           chimney.table_markdown(study, "condensed"), "",
           f"![Convergence of the chimney's frequencies]({image(FIGURES['chimney'])})", "",
           "**Where we agree and differ, and why.** "
           + ("Every entry, in both shear forms, lies above the reference, " if positive else
              "Not every entry lies above the reference, ")
           + "as the paper's frequencies lie slightly above those of [6]: with consistent mass the element "
           "is a Ritz approximation of the continuum, so its frequencies are upper bounds. The errors fall "
           f"at order {orders['nodal']:.2f} (median fitted order over the ten modes) with nodal shear "
           f"coordinates and {orders['condensed']:.2f} with condensed shear, which is why nodal is "
           "conegen's default. "
           + (f"With 5, 10 and 20 nodal elements the relative error of mode 1 is {_relative(nodal[at[5], 0])}, "
              f"{_relative(nodal[at[10], 0])}, {_relative(nodal[at[20], 0])} and of mode 10 "
              f"{_relative(nodal[at[5], -1])}, {_relative(nodal[at[10], -1])}, {_relative(nodal[at[20], -1])} "
              f"(condensed: mode 10 {_relative(condensed[at[5], -1])}, {_relative(condensed[at[10], -1])}, "
              f"{_relative(condensed[at[20], -1])}). " if len(at) == 3 else "")
           + "The paper's Table 1 compares two element formulations on the same meshes (that of [6], with "
           "linear area and inertia, and its own), not either with the continuum: "
           f"{elements[0]} condensed elements have {2 * elements[0]} DOFs per bending plane, so mode "
           f"{2 * elements[0]} is the highest such a mesh holds, far from "
           "converged for any beam. Its \"quite good\" is agreement between formulations; ours is the "
           "distance to the continuum, which only the finer meshes make small.", ""]
    return out


def _stepped_conclusions(results: tuple, default) -> str:
    """The conclusions of Example 2, each number computed from the results (as results.json holds them)."""
    angles, last = list(default.angles_deg), len(default.subelements) - 1
    zero = angles.index(0.0)
    zero_dev = max(float(np.max(np.abs(default.ratio(t)[zero] - 1))) for t in stepped.TERMS)
    n = list(default.subelements)
    half, tapered = n.index(n[-1] // 2), [a for a, angle in enumerate(angles) if angle > 0]
    errors = np.array([np.abs(default.exact_ratio(t)[tapered] - 1) for t in stepped.TERMS[:3]])
    orders = np.log(errors[..., half] / errors[..., last]) / np.log(n[last] / n[half])
    worst = np.unravel_index(np.argmax(errors[..., last]), errors.shape[:2])
    growth = [float(r.cone_over_exact("K22")[-1]) for r in results]
    grows = ("grows with L (the last column: " + ", ".join(f"{g:.3f}" for g in growth) + ")"
             if all(b > a for a, b in zip(growth, growth[1:])) else "depends on L (the last column)")
    return (f"At 0 degrees the conical element is the cylinder (the paper's remark): every ratio, for every n, is 1 "
            f"to {zero_dev:.1e} (L = {default.length_m:g} m). For a tapered cone the stepped cylinders converge, as n "
            "grows, to the exact tapered beam (the unit-load flexibility by quadrature): at L = "
            f"{default.length_m:g} m their error at n = {n[last]} is at most {errors[worst][last]:.1e} "
            f"({stepped.TERMS[worst[0]]}, {angles[tapered[worst[1]]]:g} deg), and from n = {n[half]} to {n[last]} "
            f"it falls at an observed order of {orders.min():.2f} to {orders.max():.2f} (median "
            f"{np.median(orders):.2f}, over the K terms and the tapered angles). So Ksc/Kc tends to Kexact/Kc, which "
            "is 1 only where one cubic conical element is itself exact. How far from 1 it ends depends on the growth "
            "of the radius along the element, L tan(alpha) / a0: one conical element over the exact beam, K22 at "
            f"{angles[-1]:g} deg, {grows}. The paper's figures, at a length we do not know, cannot be matched number "
            "by number; the 0-degree cone equals its cylinders at every length, and the stepped representation needs "
            "many subelements where the conical element captures the taper in one.")


def _stepped_section(results: tuple, default, image: Callable[[str], str]) -> list[str]:
    angles = list(default.angles_deg)
    last = len(default.subelements) - 1
    out = ["## Example 2: stepped cylinders versus one cone (Table 2, Figs 5-7, 9, 10)", "",
           f"**What the paper reports.** \"{SEED['example2']}\" The rest of the discussion is on a "
           "page the OCR lacks.", "",
           "**What is reconstructed.** Table 2 and the axial length are not in the available text. "
           "The cones below keep the paper's normal wall thickness (1.0 cm) and mean radius at the "
           "fixed end (2.0 cm): radial thickness t / cos(alpha), mean radius a0 + x tan(alpha), ends "
           "planar and normal to the axis. Steel E = "
           f"{stepped.E:.3g} Pa, nu = {stepped.NU}, rho = {stepped.RHO:g} kg/m^3, Cowper's shear factor. "
           f"Default length {stepped.DEFAULT_LENGTH:g} m (two outer diameters of the 0-degree cone); "
           f"also {', '.join(f'{L:g}' for L in STEPPED_LENGTHS if L != stepped.DEFAULT_LENGTH)} m. "
           f"Stepped cylinders: {stepped.RULES['midpoint']} (the rule of common rotor programs); the n "
           "cylinders form one element by condensing their interior nodes onto the free end (2 DOFs per "
           "plane, as the one conical element). The 2 x 2 free-end stiffness (K11 translation, K12 "
           "coupling, K22 rotation) is the clamped chain condensed onto the free end.", "",
           f"### Table 2 (reconstructed), L = {stepped.DEFAULT_LENGTH:g} m", "",
           stepped.table_markdown(stepped.DEFAULT_LENGTH), ""]
    numbers = {"K11": "5", "K12": "6", "K22": "7", "f1": "9", "f2": "10"}
    for term in stepped.TERMS:
        ratio, inverse = default.ratio(term), 1 / default.cone_over_exact(term)
        if term.startswith("K"):
            context = ("; the limit n -> infinity (the exact tapered beam's stiffness over one conical "
                       "element's) is ")
        else:
            context = (f"; the converged cone's frequency ({stepped.CONVERGED_ELEMENTS} conical elements) "
                       "over one conical element's is ")
        out += [f"![Fig. {numbers[term]}: {term}]({image(f'fig{numbers[term]}_{term}.png')})", "",
                f"Fig. {numbers[term]} ({term}, L = {default.length_m:g} m): at n = {default.subelements[last]} "
                "the ratio is " + ", ".join(f"{ratio[a, last]:.3f} ({angle:g} deg)" for a, angle in enumerate(angles))
                + context + ", ".join(f"{inverse[a]:.3f}" for a in range(len(angles))) + ".", ""]
    rows = ["| L (m) | " + " | ".join(f"max over angles of abs(Ksc/Kc - 1), {t}, n = 8" for t in ("K11", "K12", "K22"))
            + " | one element vs exact, K22 at the largest angle |", "|---|---|---|---|---|"]
    for r in results:
        cells = [f"{float(np.max(np.abs(r.ratio(t)[:, last] - 1))):.3f}" for t in ("K11", "K12", "K22")]
        rows.append(f"| {r.length_m:g} | " + " | ".join(cells) + f" | {r.cone_over_exact('K22')[-1]:.3f} |")
    out += ["### How the conclusions depend on the length", "",
            f"![Figs 5-7, 9, 10 at every length]({image(FIGURES['lengths'])})", "", *rows, "",
            "**Where we agree and differ, and why.** " + _stepped_conclusions(results, default), ""]
    return out


def _elasticity_section(results: tuple, tubes: tuple, image: Callable[[str], str]) -> list[str]:
    main = results[0]
    data = main.to_json()
    out = ["## Example 3: one beam element versus 3D elasticity (Fig. 8)", "",
           f"**What the paper reports.** {SEED['example3']}", "",
           "**What we compute.** The same cantilevered cones as Example 2 "
           f"(L = {data['length_m']:g} m; E = {data['E']:.3g} Pa, nu = {data['nu']}) solved as 3D linear "
           "elastic solids with scikit-fem (the mesh generated in code). Definitions: end faces planar and "
           "normal to the axis; the small-end face fully fixed; at the free face a uniform shear traction "
           "(the force) and a linear normal traction (the moment); the stiffness is the inverse of the 2 x 2 "
           "flexibility of the work-conjugate face-mean deflection and least-squares rotation. The ratio "
           "is the single conical element's free-end stiffness over the elasticity solution's.", "",
           elasticity.table_markdown(main), "",
           f"![Fig. 8]({image(FIGURES['fig8'])})", "",
           f"![Mesh convergence]({image(FIGURES['fig8_convergence'])})", ""]
    for other in results[1:]:
        out += [f"At L = {other.length_m:g} m:", "", elasticity.table_markdown(other), ""]
    out += ["**Where we agree and differ, and why.** " + elasticity.conclusions(results), "",
            elasticity.zero_angle_conclusions(tubes), ""]
    return out


def generated_markdown() -> str:
    """What was generated: one row per matrix with its prefactor and nonzero count."""
    out = ["## Generated matrices", "",
           "Element: conical Timoshenko rotor element of Greenhill, Bickford & Nelson (1985), "
           f"{len(raw_tables()['dofs'])} DOF (generated/, regenerated and checked by `make`).", "",
           "| matrix | title | prefactor | nonzero entries (of 144, or 12) |", "|---|---|---|---|"]
    for name, table in load_tables().items():
        out.append(f"| {name} | {table.title} | `{table.constant} l^{table.l_power} / "
                   f"{table.denominator}` | {len(table.entries)} |")
    return "\n".join(out) + "\n"


def document(results: Results, image: Callable[[str], str]) -> str:
    """The report in Markdown; ``image(name)`` gives the link target of a figure."""
    out = ["# conegen report: the conical element of Greenhill, Bickford & Nelson (1985)", "",
           "The paper's three numerical examples reproduced with conegen's public API, each against a "
           "reference built without the element, and the audit of the printed appendix. Every number "
           "below is in results.json beside this file; what is not the paper's data (the chimney, the "
           "cones' length, Table 2) is said where it is used.", "",
           generated_markdown(), "",
           audit_summary_markdown(results.audit), "",
           *_chimney_section(results.chimney, image),
           *_stepped_section(results.stepped, results.stepped_default, image),
           *_elasticity_section(results.elasticity, results.tubes, image)]
    return "\n".join(out).rstrip() + "\n"


#: A number in exponent notation (1.9e-05, +8.4e-01): the browser may break a line after its '-'.
_EXPONENT_NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?e[-+]?\d+")
#: The text between two tags (not inside one: the embedded figures' base64 is no text).
_TEXT = re.compile(r">([^<]+)<")


def _numbers_unbroken(body: str) -> str:
    """Every number in exponent notation in the text of ``body`` in a ``<span class="number">``, which
    the page's style keeps on one line."""
    def spans(text: re.Match) -> str:
        return ">" + _EXPONENT_NUMBER.sub(r'<span class="number">\g<0></span>', text[1]) + "<"

    return _TEXT.sub(spans, body)


def html_document(markdown_text: str, title: str) -> str:
    """A self-contained HTML page of the Markdown (Python-Markdown, tables); no line breaks inside a number."""
    import markdown

    body = _numbers_unbroken(markdown.markdown(markdown_text, extensions=["tables"], output_format="html"))
    style = ("body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;line-height:1.45}"
             "table{border-collapse:collapse;margin:1em 0;font-size:90%}"
             "td,th{border:1px solid #999;padding:.2em .5em;text-align:right}"
             "img{max-width:100%;display:block;margin:1em auto}code{font-size:90%}.number{white-space:nowrap}")
    return (f"<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n"
            f"<style>{style}</style>\n</head>\n<body>\n{body}\n</body>\n</html>\n")


def write(out: Path, *, cache: Path, recompute: bool = False, progress: Progress | None = None,
          elasticity_options: dict | None = None) -> Results:
    """Run everything and write ``out``/report.md, report.html, results.json, audit.json, audit.md and the
    figures (report.html last: ``make`` takes it for the whole folder)."""
    out = Path(out)
    progress = progress if progress is not None else Progress(STAGES)
    results = run(out, cache=Path(cache), recompute=recompute, progress=progress,
                  elasticity_options=elasticity_options)
    progress.stage(f"writing {out}/report.md, report.html, results.json, audit.json, audit.md")
    text = document(results, image=lambda name: name)

    def embedded(name: str) -> str:
        return "data:image/png;base64," + base64.b64encode((out / name).read_bytes()).decode("ascii")

    html = html_document(document(results, image=embedded), "conegen report")
    write_atomic(out / "results.json", (json.dumps(results_json(results), indent=1, sort_keys=True) + "\n").encode())
    write_atomic(out / "audit.json", results.audit.to_json().encode("utf-8"))
    write_atomic(out / "audit.md", audit_markdown(results.audit).encode("utf-8"))
    write_atomic(out / "report.md", text.encode("utf-8"))
    write_atomic(out / "report.html", html.encode("utf-8"))
    return results
