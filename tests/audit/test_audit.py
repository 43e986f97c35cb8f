"""The audit of the printed appendix: its verdicts, its honesty, its typed result and its JSON.

The audit itself runs on exact integers; these tests pin what it concludes and
check that it can fail: a planted digit error becomes a mismatch, an unneeded
correction is refused, every non-exact line carries its reasons, illegible text
is counted apart, and an index read from a letter is a listed correction.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import os
import re
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

from conegen.audit import STATUSES, AuditReport, run_audit
from conegen.audit.checks import check_entry
from conegen.audit.classify import audit_line
from conegen.audit.layouts import ADOPTED
from conegen.audit.markdown import audit_markdown, audit_summary_markdown
from conegen.audit.reading import MEMBER
from conegen.audit.results import MisprintArgument, SystematicCorrection, TextualCorrection
from conegen.audit.transcription import layout_reading, listing_transforms, load_transcription

SEED = Path(__file__).resolve().parents[2].parent / "shared" / "seed" / "000_128c8d41b6a95b19.txt"


@pytest.fixture(scope="module")
def report() -> AuditReport:
    return run_audit(with_layouts=True)


@pytest.fixture(scope="module")
def transcription() -> dict:
    return load_transcription()


def _line(transcription: dict, line_id: str) -> dict:
    return copy.deepcopy(next(line for line in transcription["line"] if line["id"] == line_id))


ILLEGIBLE = {"phi.row1", "phi.row2", "phi1", "chi2", "d2", "d3", "d4",
             "MT.prefactor", "MR.prefactor", "Q.prefactor"}


def test_no_mismatch_and_expected_verdicts(report: AuditReport) -> None:
    summary = report.summary
    assert summary.mismatch == 0 and report.mismatches == ()
    assert summary.to_dict() == {"exact": 24, "ocr_corrected": 20, "illegible": 10, "systematic": 9,
                                 "misprint": 3, "mismatch": 0}
    assert report.group_counts("entries").to_dict() == {
        "exact": 14, "ocr_corrected": 15, "illegible": 0, "systematic": 9, "misprint": 3, "mismatch": 0}
    status = {e.id: e.status for e in report.entries}
    assert status["MR.1"] == "exact"
    assert status["MR.9"] == "ocr-corrected"  # 48684 -> 48384
    assert status["MT.2"] == "systematic"  # the listing is 2 N MT
    assert status["MT.1"] == "misprint" and status["Q.1"] == "misprint" and status["Q.2"] == "misprint"


def test_summary_adds_up(report: AuditReport) -> None:
    entries, summary, by_group = report.entries, report.summary, report.summary_by_group
    assert list(summary.to_dict()) == [s.replace("-", "_") for s in STATUSES]
    assert summary.total == len(entries) == 66
    for status in STATUSES:
        assert sum(g.counts.count(status) for g in by_group) == summary.count(status), status
    for group in by_group:
        assert group.counts.total == sum(e.group == group.group for e in entries), group.group
    assert [g.group for g in by_group] == ["entries", "prefactors", "shape functions", "definitions"]
    assert report.group_counts("entries").total == sum(e.kind == "entry" for e in entries) == 41
    listed = report.corrections
    textual = [c for e in entries for c in e.textual_corrections]
    assert listed.total == len(textual) == listed.by_status.total == 44
    assert listed.by_status.illegible == 13 and listed.index_glyph == 11 and listed.all_necessary


def test_illegible_lines_are_counted_apart_with_reasons(report: AuditReport) -> None:
    illegible = [e for e in report.entries if e.status == "illegible"]
    assert {e.id for e in illegible} == ILLEGIBLE
    assert report.summary.illegible == len(ILLEGIBLE)
    for entry in illegible:
        reason = entry.illegible
        assert re.search(r"\b(lost|illegible|cut)\b", reason) and "derived" in reason, entry.id
    # Nothing else carries a reason of text lost to the derivation.
    assert all(e.illegible is None for e in report.entries if e.status != "illegible")


def test_a_wrong_fill_in_of_an_illegible_line_is_a_mismatch(transcription: dict) -> None:
    line = _line(transcription, "chi2")
    line["corrections"][0]["to"] = "1 - xi"
    assert audit_line(line, listing_transforms(transcription)).status == "mismatch"


def test_index_glyphs_are_listed_corrections(report: AuditReport) -> None:
    entries = {e.id: e for e in report.entries}
    glyphs = {e.id: [c for c in e.textual_corrections if c.is_index_glyph] for e in entries.values()}
    glyphs = {k: v for k, v in glyphs.items() if v}
    assert set(glyphs) == {"MT.10", "MT.11", "Q.1", "Q.2", "Q.6", "Q.8", "Q.9", "Q.10", "Q.11", "Q.12"}
    assert [c.from_text for c in glyphs["Q.6"]] == ["{Qce}"] and [c.to_text for c in glyphs["Q.8"]] == ["{Qc8}"]
    for line_id, corrections in glyphs.items():
        assert entries[line_id].status != "exact", line_id
        assert all(c.necessary for c in corrections), line_id
    assert entries["Q.6"].status == entries["Q.8"].status == "ocr-corrected"


def test_every_index_in_a_reading_is_printed_as_digits(transcription: dict) -> None:
    """An index the OCR shows as letters must come from a listed correction, never the reading."""
    for line in transcription["line"]:
        if line["kind"] != "entry":
            continue
        printed = re.sub(r"\s+", "", line["printed"]).replace(".", ",")
        for side in line["reading"].split(" = "):
            match = MEMBER.match(side.strip())
            if match is None or match.group(6) == "?":
                continue
            shown = (f"({match.group(2)},{match.group(3)})" if match.group(2)
                     else f"{match.group(5)}{match.group(6)}")
            assert shown.lower() in printed.lower(), (line["id"], side)


def test_every_non_exact_entry_is_explained(report: AuditReport) -> None:
    for entry in report.entries:
        if entry.status == "exact":
            assert entry.corrections == ()
            continue
        assert entry.corrections or entry.status == "illegible", entry.id
        for correction in entry.corrections:
            if isinstance(correction, MisprintArgument):
                assert correction.derived_satisfies and not correction.printed_satisfies
            elif not isinstance(correction, SystematicCorrection):
                assert correction.necessary, (entry.id, correction)


def test_a_planted_digit_error_is_a_mismatch(transcription: dict) -> None:
    line = _line(transcription, "MR.1")
    line["reading"] = line["reading"].replace("435456", "435457")
    assert audit_line(line, listing_transforms(transcription)).status == "mismatch"


def test_a_planted_sign_error_is_a_mismatch(transcription: dict) -> None:
    line = _line(transcription, "MR.7")
    line["reading"] = line["reading"].replace("-(6,3)", "(6,3)")
    assert audit_line(line, listing_transforms(transcription)).status == "mismatch"


@pytest.mark.parametrize("line_id", ["MR.6", "Q.1", "d4"])
def test_an_unneeded_correction_is_refused(transcription: dict, line_id: str) -> None:
    line = _line(transcription, line_id)
    text = line["reading"].split()[-1]
    line["corrections"].append({"from": text, "to": text, "kind": "digit", "note": "no-op"})
    result = audit_line(line, listing_transforms(transcription))
    assert result.status == "mismatch" and "not necessary" in result.problem


def test_the_transform_is_needed_for_the_mt_listing(transcription: dict) -> None:
    line = _line(transcription, "MT.3")
    assert audit_line(line, {}).status == "mismatch"
    assert audit_line(line, listing_transforms(transcription)).status == "systematic"


def test_adopted_layout_scores_best(report: AuditReport) -> None:
    layouts = report.layouts
    assert layouts.candidates == 3072
    assert layouts.tied_with_adopted == 1
    assert layouts.best[0].adopted and layouts.best[0] == layouts.adopted
    assert (layouts.adopted.matched, layouts.adopted.members) == (80, 97)
    assert layouts.best[1].matched < layouts.adopted.matched


def test_mt_listing_under_both_readings_of_its_prefactor(report: AuditReport) -> None:
    """The factor 2 rests on the illegible prefactor: both readings are scored."""
    (item,) = report.layouts.prefactor_readings
    assert item.line == "MT.prefactor"
    best, alternative = item.readings
    assert best.adopted and not alternative.adopted
    assert (best.ratio, alternative.ratio) == (1, Fraction(1, 2))
    scores = [(r.members, r.as_two_n_m, r.as_n_m, r.plain_best) for r in (best, alternative)]
    assert scores == [(37, 36, 5, 3), (37, 5, 36, 16)]
    assert best.as_two_n_m == report.layouts.adopted.transformed_matched
    assert alternative.plain_tied == 8


def test_summary_markdown_names_readings_counts_and_misprints(report: AuditReport) -> None:
    text = audit_summary_markdown(report)
    summary = report.summary
    all_row = next(row for row in text.splitlines() if row.startswith("| all |"))
    assert all_row.split("|")[-2].strip() == str(summary.total)
    assert f"| illegible | 0 | 3 | 4 | 3 | {summary.illegible} |" in text
    assert "44 textual corrections" in text and "11 of the 44 are index glyphs" in text
    for member in ("(6,5) of the MT listing", "{Qc1} of the Q listing", "{Qc2} of the Q listing"):
        assert member in text, member
    assert "Best reading" in text and "as a plain [MT] at best 3" in text
    assert "`M = mu*A_i*l/(2*9!)`" in text and "as a plain [MT] at best 16" in text
    assert "| exact | 14 | 0 | 4 | 6 | 24 |" in text  # 14 of the 24 exact lines are matrix entries


def test_unprinted_entries_are_listed(report: AuditReport) -> None:
    unprinted = {item.matrix: item for item in report.unprinted}
    for name in ("MR", "Qc", "Qs", "MT"):
        assert unprinted[name].not_shown == (), name
    assert {name: item.misprinted for name, item in unprinted.items() if item.misprinted} == {
        "MT": ("(6,5)",), "Qc": ("{Qc1}", "{Qc2}"), "Qs": ("{Qs1}", "{Qs2}")}
    text = audit_markdown(report)
    assert "all shown; (6,5) only with a misprinted value" in text
    assert "all shown; {Qc1}, {Qc2} only with a misprinted value" in text
    assert unprinted["MT"].listing == "2 [N][MT]" and unprinted["MT"].nonzero == 36
    assert len(unprinted["KB"].not_shown) == unprinted["KB"].nonzero == 42
    assert len(unprinted["G"].not_shown) == 36


def test_every_printed_text_is_verbatim_in_the_seed(transcription: dict) -> None:
    if not SEED.exists():
        # CI lays shared/ beside the clone: there a missing seed is an error.
        if os.environ.get("CI") and SEED.parents[1].exists():
            pytest.fail(f"the seed is missing at {SEED}")
        pytest.skip(f"the seed is not beside this checkout ({SEED})")
    seed_lines = [line.strip() for line in SEED.read_text(encoding="utf-8").splitlines()]
    for line in transcription["line"]:
        for part in line["printed"].splitlines():
            # Two-column body text (eqs 3-4) shares its OCR lines with prose.
            assert any(part.strip() in seed_line for seed_line in seed_lines), (line["id"], part)
    # ... and every line of the appendix is transcribed or listed as heading/prose.
    start = seed_lines.index("APPENDIX")
    known = {p.strip() for line in transcription["line"] for p in line["printed"].splitlines()}
    known |= {s["text"] for s in transcription["skipped"]}
    for text in seed_lines[start:]:
        if text and not text.startswith("Journal of Vibration"):
            assert text in known, text


def test_cli_json_format() -> None:
    result = subprocess.run([sys.executable, "-m", "conegen", "audit", "--json"],
                            capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert list(data["summary"]) == sorted(s.replace("-", "_") for s in STATUSES)
    for entry in data["entries"]:
        assert {"printed", "matrix", "status", "corrections"} <= set(entry)
        assert entry["status"] in STATUSES
    assert data == run_audit().to_dict()


def test_mt_listing_is_the_generated_coriolis_matrix(transcription: dict) -> None:
    """The systematic transform 2 N MT of the MT listing is the derived MTC itself."""
    for line in transcription["line"]:
        if line["kind"] != "entry" or line["matrix"] != "MT":
            continue
        reading = layout_reading(line)
        plain = check_entry(reading, "MTC", ADOPTED, None)
        transformed = check_entry(reading, "MT", ADOPTED, "coriolis")
        assert (plain.ok, plain.failed) == (transformed.ok, transformed.failed), line["id"]
        assert plain.ok or line["id"] == "MT.1"  # MT.1: the misprinted (6,5)


def test_the_report_is_frozen(report: AuditReport) -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        report.entries[0].status = "exact"  # type: ignore[misc]


def test_json_written_is_to_dict(report: AuditReport, tmp_path: Path) -> None:
    """``conegen audit --json-out`` and ``--markdown`` write ``to_dict()`` and the Markdown of one run."""
    out, markdown = tmp_path / "audit.json", tmp_path / "audit.md"
    result = subprocess.run([sys.executable, "-m", "conegen", "audit", "--json-out", str(out),
                             "--markdown", str(markdown)], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    assert out.read_text(encoding="utf-8") == report.to_json()
    assert json.loads(out.read_text(encoding="utf-8")) == report.to_dict()
    assert markdown.read_text(encoding="utf-8") == audit_markdown(report)
    assert result.stdout.startswith("audit of the printed appendix: exact 24, ocr-corrected 20, illegible 10")
    assert result.stderr == ""  # no progress display: stderr is no terminal


def test_the_json_document_holds_each_part(report: AuditReport) -> None:
    """The parts of ``to_dict()`` are those of the typed report, and skipping the layouts drops only them."""
    data = report.to_dict()
    assert set(data) == {"entries", "summary", "summary_by_group", "corrections", "misprints", "listings",
                         "not_audited", "unprinted", "layouts"}
    assert [e["id"] for e in data["entries"]] == [e.id for e in report.entries]
    assert [(m["line"], m["listing"], m["member"]) for m in data["misprints"]] == [
        ("MT.1", "MT", "(6,5)"), ("Q.1", "Q", "{Qc1}"), ("Q.2", "Q", "{Qc2}")]
    assert data["layouts"]["adopted"]["MT_matched"] == report.layouts.adopted.transformed_matched == 36
    assert data["layouts"]["prefactor_readings"][0]["readings"][1]["ratio"] == "1/2"
    without = run_audit(with_layouts=False)
    assert without.layouts is None
    assert without.to_dict() == {k: v for k, v in data.items() if k != "layouts"}


def test_progress_counts_every_step_to_the_total(report: AuditReport) -> None:
    """``run_audit(progress=...)`` reports ``(done, total)`` after each line classified and each
    layout scored (the scores, and each reading of an illegible prefactor): done counts 1, 2, ...
    up to the total, which is fixed from the start; without the layouts only the lines count."""
    for with_layouts in (True, False):
        calls: list[tuple[int, int]] = []
        result = run_audit(with_layouts=with_layouts, progress=lambda done, total: calls.append((done, total)))
        total = len(report.entries)
        if with_layouts:
            total += report.layouts.candidates * (1 + 2 * len(report.layouts.prefactor_readings))
        assert calls == [(done, total) for done in range(1, total + 1)], (with_layouts, calls[:3], calls[-3:])
        assert result.to_dict() == (report.to_dict() if with_layouts else
                                    {k: v for k, v in report.to_dict().items() if k != "layouts"})


def _rendered(markdown_text: str) -> tuple[str, str]:
    """The HTML of Python-Markdown (tables, as the report) and its text (tags out, entities read)."""
    import html

    import markdown

    page = markdown.markdown(markdown_text, extensions=["tables"], output_format="html")
    return page, html.unescape(re.sub(r"<[^>]+>", "", page))


def test_formulas_and_printed_text_reach_html_as_written(report: AuditReport) -> None:
    """Rendered to HTML, neither audit.md nor the report's audit section turns a formula's ``*`` into
    italics: no ``<em>``, and every misprint's printed and derived value, and every correction's
    from/to text, is in the page's text as written."""
    for text in (audit_markdown(report), audit_summary_markdown(report)):
        page, shown = _rendered(text)
        assert "<em>" not in page and "<strong>" not in page.replace("<strong>Listing", ""), page[:200]
        for m in report.misprints:
            assert m.argument.printed in shown and m.argument.derived in shown, m.argument.member
    _, shown = _rendered(audit_markdown(report))
    corrections = [c for e in report.entries for c in e.corrections if isinstance(c, TextualCorrection)]
    assert corrections
    for c in corrections:
        assert c.from_text in shown and c.to_text in shown, (c.from_text, c.to_text)
    for e in report.entries:
        for c in e.corrections:
            if isinstance(c, (MisprintArgument, TextualCorrection)):
                assert " ".join(c.note.split()) in " ".join(shown.split()), c.note
