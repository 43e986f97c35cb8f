"""The main job's report (conegen.paper.report, ``conegen report``, ``make``): the files, the
results.json schema of the report's issue, the self-contained HTML, and that the numbers the
report shows are those of results.json. The elasticity part runs on a coarse mesh here (its
own convergence is tested in tests/paper/test_paper_elasticity.py); everything else as ``make``."""

from __future__ import annotations

import base64
import html.parser
import io
import json
import math
import re

import numpy as np
import pytest

from conegen import cli
from conegen.audit.markdown import audit_markdown
from conegen.element.coefficients import load_tables
from conegen.paper import elasticity, report, stepped
from conegen.paper.requirements import paper_requirements

COARSE = {"mesh": elasticity.MeshSpec(axial=2, circumferential=2, radial=1, levels=3), "harmonic": (16, 4)}
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    stream = io.StringIO()
    results = report.write(out, cache=out / "cache", progress=report.Progress(report.STAGES, stream),
                           elasticity_options=COARSE)
    return out, results, stream.getvalue()


def _images(markdown: str) -> list[str]:
    return re.findall(r"!\[[^\]]*\]\(([^)]+)\)", markdown)


def test_files_figures_and_progress(written):
    out, _, progress = written
    for name in ("report.md", "report.html", "results.json", "audit.json", "audit.md"):
        assert (out / name).stat().st_size > 0, name
    images = _images((out / "report.md").read_text())
    expected = set(report.FIGURES.values()) | {f"fig{n}_{t}.png" for n, t in
                                              (("5", "K11"), ("6", "K12"), ("7", "K22"), ("9", "f1"), ("10", "f2"))}
    assert set(images) == expected
    for name in images:
        assert (out / name).read_bytes()[:8] == PNG, name
    lines = progress.strip().splitlines()
    stages = [line for line in lines if line.startswith("[report ")]
    assert [s.split()[1] for s in stages] == [f"{i}/{report.STAGES}" for i in range(1, report.STAGES + 1)]
    assert any("deg" in line for line in lines)  # the elasticity solves report per cone
    assert not list(out.glob(".*.tmp"))


def _finite_numbers(value) -> bool:
    if isinstance(value, dict):
        return all(_finite_numbers(v) for v in value.values())
    if isinstance(value, list):
        return all(_finite_numbers(v) for v in value)
    if isinstance(value, float):
        return math.isfinite(value)
    return True


def test_results_json_schema(written):
    out, _, _ = written
    data = json.loads((out / "results.json").read_text())
    chimney = data["chimney"]
    assert set(chimney["geometry"]) == {"L", "ri0", "ro0", "riL", "roL", "E", "G", "rho", "shear_factor", "bc"}
    assert chimney["geometry"]["bc"] == "cf"
    assert len(chimney["reference_hz"]) == 10 and chimney["elements"][:3] == [5, 10, 20]
    assert np.shape(chimney["frequency_hz"]) == (len(chimney["elements"]), 10)
    steps = data["stepped_cylinders"]
    angles = steps["angles_deg"]
    assert steps["subelements"] == list(range(1, 9)) and angles == [0.0, 15.0, 30.0, 45.0, 60.0]
    for term in ("K11", "K12", "K22", "f1", "f2"):
        assert np.shape(steps[f"{term}_ratio"]) == (len(angles), 8), term
    assert [r["length_m"] for r in steps["lengths"]] == list(report.STEPPED_LENGTHS)
    elastic = data["elasticity"]
    assert elastic["mean_radius_m"] == 0.02 and elastic["thickness_m"] == 0.01
    assert {"length_m", "E", "nu", "angles_deg"} <= set(elastic)
    n = len(elastic["angles_deg"])
    for term in ("K11", "K12", "K22"):
        assert np.shape(elastic[f"{term}_ratio"]) == (n,)
    for key in ("K_elasticity", "K_element"):
        K = np.array(elastic[key])
        assert K.shape == (n, 2, 2) and np.allclose(K, K.transpose(0, 2, 1), rtol=1e-12), key
    ratio = np.array(elastic["K_element"])[:, 0, 0] / np.array(elastic["K_elasticity"])[:, 0, 0]
    np.testing.assert_allclose(ratio, elastic["K11_ratio"], rtol=1e-12)
    assert [g["matrix"] for g in data["generated"]][:2] == ["MT", "MR"]
    assert all(g["nonzero_entries"] > 0 and g["denominator"] > 0 for g in data["generated"])
    assert _finite_numbers(data)


def test_report_numbers_come_from_results(written):
    """Spot checks that the report's tables show results.json's numbers (formatted)."""
    out, results, _ = written
    text = (out / "report.md").read_text()
    data = json.loads((out / "results.json").read_text())
    for f in data["chimney"]["reference_hz"]:
        assert f"| {f:.6g} |" in text
    default = results.stepped_default
    for term in ("K11", "K12", "K22"):
        assert f"{default.ratio(term)[-1, -1]:.3f} (60 deg)" in text
    for value in data["elasticity"]["K22_ratio"]:
        assert f"{value:.4f}" in text
    zero = data["stepped_cylinders"]["angles_deg"].index(0.0)
    assert np.allclose(data["stepped_cylinders"]["K22_ratio"][zero], 1.0, rtol=0, atol=1e-10)


def _prose(out) -> str:
    """The report's sentences: report.md without its tables and figures, each paragraph on one line."""
    lines = (out / "report.md").read_text().splitlines()
    return "\n".join(line for line in lines if not line.startswith(("|", "![")))


def test_example2_sentences_are_computed_from_results_json(written):
    """Example 2's conclusions state what results.json holds: the 0-degree ratios' distance from 1 (which
    the unrounded ratios let one check), the stepped cylinders' error at n = 8 and observed order from
    n = 4 to 8, and the one-element error over the lengths; no order is typed in."""
    out, _, _ = written
    text, data = _prose(out), json.loads((out / "results.json").read_text())["stepped_cylinders"]
    angles, n = data["angles_deg"], data["subelements"]
    zero = angles.index(0.0)
    deviation = max(float(np.max(np.abs(np.array(data[f"{t}_ratio"][zero]) - 1))) for t in stepped.TERMS)
    assert 0 < deviation < 1e-10
    assert f"every ratio, for every n, is 1 to {deviation:.1e} (L = {data['length_m']:g} m)" in text
    tapered = [a for a, angle in enumerate(angles) if angle > 0]
    errors = np.abs(np.array([data[f"{t}_stepped_over_exact"] for t in ("K11", "K12", "K22")])[:, tapered] - 1)
    half, last = n.index(4), n.index(8)
    orders = np.log(errors[..., half] / errors[..., last]) / np.log(2)
    assert (f"at n = 8 is at most {errors[..., last].max():.1e}" in text
            and f"observed order of {orders.min():.2f} to {orders.max():.2f} (median {np.median(orders):.2f}" in text)
    growth = [r["cone_over_exact"]["K22"][-1] for r in data["lengths"]]
    assert ", ".join(f"{g:.3f}" for g in growth) in text
    assert "n^-2" not in text and "~1e-12" not in text


def test_example3_sentences_are_computed_from_results_json(written):
    """Example 3's conclusions on the tube (0 deg) and at the largest angle state results.json's numbers:
    the tube's ratios at every length, where K11's deviation changes sign, the flexibility offset of f22
    and the tip-flexibility ratios; no end effect "falling as 1/L" blamed on the fixed face."""
    out, _, _ = written
    text, data = _prose(out), json.loads((out / "results.json").read_text())["elasticity"]
    tubes = sorted(data["tubes"], key=lambda r: r["length_m"])
    assert [r["length_m"] for r in tubes] == sorted(report.TUBE_LENGTHS)
    for r in tubes:
        ratios = ", ".join(f"{r[f'{t}_ratio'][0]:.4f}" for t in ("K11", "K12", "K22"))
        assert f"{ratios} (L = {r['length_m']:g} m)" in text
    deviation = [r["K11_ratio"][0] - 1 for r in tubes]
    for a, b, r, s in zip(deviation, deviation[1:], tubes, tubes[1:]):
        assert (f"between L = {r['length_m']:g} and {s['length_m']:g} m" in text) == (a * b < 0)
    element = [np.linalg.inv(r["K_element"][0]) for r in tubes]
    solid = [np.linalg.inv(r["K_elasticity"][0]) for r in tubes]
    offset = np.array([s[1, 1] - e[1, 1] for s, e in zip(solid, element)])
    assert f"by {abs(offset.mean()):.3e} rad/(N m)" in text or f"by {abs(offset).min():.3e} to" in text
    assert ", ".join(f"{s[0, 0] / e[0, 0]:.4f}" for s, e in zip(solid, element)) in text
    assert "fixed face also stops" not in text and "an end effect that falls as 1/L" not in text
    coupling = [K[-1][0][1] ** 2 / (K[-1][0][0] * K[-1][1][1]) for K in (data["K_elasticity"], data["K_element"])]
    assert f"c is {coupling[0]:.3f} for the solid against {coupling[1]:.3f} for the element" in text


def _page_text(page: str) -> str:
    import html

    return html.unescape(re.sub(r"<[^>]+>", "", page))


def test_formulas_reach_the_page_as_written(written):
    """report.html (the Markdown rendered) turns no ``*`` of a formula into italics: no ``<em>`` at
    all, and each generated matrix's prefactor and each misprint's printed and derived value is in the
    page's text as written."""
    out, results, _ = written
    page = (out / "report.html").read_text()
    assert "<em>" not in page
    shown = _page_text(page)
    for table in load_tables().values():
        assert f"{table.constant} l^{table.l_power} / {table.denominator}" in shown, table.constant
    for m in results.audit.misprints:
        assert m.argument.printed in shown and m.argument.derived in shown, m.argument.member


def test_numbers_do_not_wrap_inside(written):
    """Each number in exponent notation in the page's text sits in a span the style keeps on one line
    (the browser would break "1.91e-" / "05" at 1280 px)."""
    out, _, _ = written
    page = (out / "report.html").read_text()
    assert ".number{white-space:nowrap}" in page
    body = page.split("<body>", 1)[1]
    outside = "".join(re.findall(r">([^<]*)<", re.sub(r'<span class="number">[^<]*</span>', "", body)))
    loose = re.findall(r"\d+(?:\.\d+)?e[-+]?\d+", outside)
    assert not loose, loose[:5]
    assert len(re.findall(r'<span class="number">[-+]?\d+(?:\.\d+)?e[-+]?\d+</span>', body)) > 100


class _Sources(html.parser.HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.sources, self.links = [], []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "img":
            self.sources.append(attrs.get("src", ""))
        for key in ("href", "src"):
            if key in attrs and tag != "img":
                self.links.append(attrs[key])


def test_html_is_self_contained(written):
    """Every figure of report.md is embedded in report.html as a data URI of the same PNG bytes,
    and the page loads nothing else."""
    out, _, _ = written
    parser = _Sources()
    parser.feed((out / "report.html").read_text())
    names = _images((out / "report.md").read_text())
    assert len(parser.sources) == len(names) and not parser.links
    for source, name in zip(parser.sources, names):
        prefix = "data:image/png;base64,"
        assert source.startswith(prefix)
        assert base64.b64decode(source[len(prefix):]) == (out / name).read_bytes()


def test_stepped_figures_follow_the_default_length(written):
    _, results, _ = written
    assert results.stepped_default.length_m == stepped.DEFAULT_LENGTH


def test_the_audit_files_are_those_of_the_one_run(written):
    """audit.json is the report's own audit (``to_dict()``), audit.md its Markdown, and results.json
    carries its counts: one run of the audit feeds every file of the folder."""
    out, results, _ = written
    assert json.loads((out / "audit.json").read_text()) == results.audit.to_dict()
    assert (out / "audit.json").read_text() == results.audit.to_json()
    assert (out / "audit.md").read_text() == audit_markdown(results.audit)
    data = json.loads((out / "results.json").read_text())
    assert data["audit"]["summary"] == results.audit.summary.to_dict()
    assert data["audit"]["summary_by_group"]["entries"] == results.audit.group_counts("entries").to_dict()
    assert results.audit.layouts is not None and f"{results.audit.summary.exact} |" in (out / "report.md").read_text()


def test_paper_requirements_are_the_paper_extra():
    """The check reads pyproject.toml's ``paper`` extra from conegen's installed metadata."""
    import tomllib
    from pathlib import Path

    pyproject = tomllib.loads((Path(__file__).resolve().parents[2] / "pyproject.toml").read_text(encoding="utf-8"))
    extra = pyproject["project"]["optional-dependencies"]["paper"]
    assert paper_requirements() == [re.match(r"[A-Za-z0-9._-]+", r).group(0) for r in extra]
    assert paper_requirements() == ["matplotlib", "scikit-fem", "markdown"]


@pytest.mark.parametrize("absent", [("scikit-fem",), ("matplotlib", "markdown")])
def test_cli_names_missing_optional_packages(monkeypatch, capsys, tmp_path, absent):
    """Without a package of the paper extra, `conegen report` names it and the extra in one line,
    exit status 2, before writing anything."""
    from importlib import metadata

    real = metadata.distribution

    def distribution(name):
        if name in absent:
            raise metadata.PackageNotFoundError(name)
        return real(name)

    monkeypatch.setattr(metadata, "distribution", distribution)
    assert cli.main(["report", "--out", str(tmp_path / "r")]) == 2
    captured = capsys.readouterr()
    assert captured.err == f"conegen report: needs {', '.join(absent)} (pip install 'conegen[paper]')\n"
    assert captured.out == ""
    assert not (tmp_path / "r").exists()
