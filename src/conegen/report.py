"""Human-readable audit and run reports (Markdown)."""

from __future__ import annotations

from .audit import STATUSES
from .element.coefficients import load_tables, raw_tables


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _status_table(report: dict) -> list[str]:
    """Lines by status (rows) and group (columns), with totals."""
    by_group = report["summary_by_group"]
    groups = list(by_group)
    out = ["| status | " + " | ".join(groups) + " | all lines |",
           "|---|" + "---|" * (len(groups) + 1)]
    for status in STATUSES:
        key = status.replace("-", "_")
        out.append(f"| {status} | " + " | ".join(str(by_group[g][key]) for g in groups)
                   + f" | {report['summary'][key]} |")
    out.append("| all | " + " | ".join(str(sum(by_group[g].values())) for g in groups)
               + f" | {sum(report['summary'].values())} |")
    return out


def _corrections_sentence(report: dict) -> str:
    listed = report["corrections"]
    by_status = listed["by_status"]
    necessary = "each shown necessary" if listed["all_necessary"] else "NOT all necessary (see PROBLEM)"
    return (f"{listed['total']} textual corrections are listed, {necessary}: "
            f"{by_status['ocr_corrected']} on ocr-corrected lines and {by_status['misprint']} on "
            f"misprint lines, and {by_status['illegible']} fill-ins from the derivation on the "
            f"{report['summary']['illegible']} illegible lines, which are not evidence; "
            f"{listed['index_glyph']} of the {listed['total']} are index glyphs (a letter read as "
            f"an index digit).")


def _misprint_items(report: dict) -> list[str]:
    return [f"- {m['member']} of the {m['listing']} listing (line {m['line']}): printed {m['printed']}, "
            f"derived {m['derived']}; the {m['argument']} rule holds for the derived value only."
            for m in report["misprints"]]


def _layout_sentence(layouts: dict) -> str:
    adopted = layouts["adopted"]
    text = (f"The adopted layout `{adopted['layout']}` matches {adopted['matched']} of {adopted['members']} "
            f"printed members as read (index glyphs read as digits, no other correction); ")
    if layouts["best"][0]["adopted"] and layouts["tied_with_adopted"] == 1:
        runner_up = layouts["best"][1]
        return text + (f"it is the best of {layouts['candidates']} candidates (next: "
                       f"{runner_up['matched']}, `{runner_up['layout']}`).")
    best = layouts["best"][0]
    return text + (f"{layouts['tied_with_adopted']} of {layouts['candidates']} candidates reach that "
                   f"score, and the best (`{best['layout']}`) matches {best['matched']}.")


def _prefactor_reading_items(layouts: dict) -> list[str]:
    """The listing's scores under each reading of its illegible prefactor line."""
    out = []
    for item in layouts["prefactor_readings"]:
        name = item["matrix"]
        for r in item["readings"]:
            label = "Best reading" if r["adopted"] else "Alternative reading"
            ratio = "" if r["ratio"] == "1" else f"{r['ratio']} x the derived prefactor; "
            ties = f" and {r['plain_tied'] - 1} other layouts" if r["plain_tied"] > 1 else ""
            out.append(
                f"- {label} of the illegible line {item['line']}: `{r['reading']}` ({ratio}"
                f"{r['note']}). Read as 2 [N][{name}] the {name} listing matches {r['two_N_M']} of "
                f"{r['members']} members, as [N][{name}] {r['N_M']}, as a plain [{name}] at best "
                f"{r['plain_best']} (`{r['plain_best_layout']}`{ties}).")
    return out


def audit_summary_markdown(report: dict) -> str:
    """A short audit section to embed in a larger report: counts, corrections, misprints, layout."""
    groups = ("Printed lines by status and group (entries: the matrix and vector entries; the other "
              "groups are prefactors, shape functions and definitions):")
    misprints = ("Misprints (an independent sum rule holds for the derived value and fails for the "
                 "printed one):")
    out = ["## Audit of the printed appendix", "", groups, "", *_status_table(report), "",
           _corrections_sentence(report), "", misprints, "", *_misprint_items(report), ""]
    layouts = report.get("layouts")
    if layouts:
        out += ["DOF layout. " + _layout_sentence(layouts), "", *_prefactor_reading_items(layouts), ""]
    return "\n".join(out)


def audit_markdown(report: dict) -> str:
    """The audit as Markdown: summary, layout scores, every line with its reasons."""
    out = ["# Audit of the printed appendix", "", *_status_table(report), "",
           _corrections_sentence(report), ""]
    for listing in report["listings"]:
        out += [f"**Listing {listing['matrix']}: {listing['transform']}.** "
                + " ".join(listing["note"].split()), ""]
    layouts = report.get("layouts")
    if layouts:
        out += ["## DOF layout", "",
                f"{layouts['candidates']} signed permutations of the DOF kinds were scored. "
                + _layout_sentence(layouts),
                "", "How a listing reads depends on its illegible prefactor line:", "",
                *_prefactor_reading_items(layouts), "",
                "| layout (printed 1..4, shear 9/10 kinds) | members matched |", "|---|---|"]
        for score in layouts["best"]:
            mark = " (adopted)" if score["adopted"] else ""
            out.append(f"| `{score['layout']}`{mark} | {score['matched']} / {score['members']} |")
        out.append("")
    out += ["## Lines", "", "| id | printed (OCR) | status | corrections and reasons |", "|---|---|---|---|"]
    for entry in report["entries"]:
        reasons = [f"illegible: {entry['illegible']}"] if "illegible" in entry else []
        for c in entry["corrections"]:
            if c["kind"] == "systematic":
                reasons.append(f"systematic: {c['transform']}")
            elif c["kind"] == "misprint":
                reasons.append(f"misprint of {c['member']} by {c['argument']}: derived {c['derived']} "
                               f"satisfies it, printed {c['printed']} does not. {c['note']}")
            else:
                fill = "fill-in from the derivation, " if entry["status"] == "illegible" else ""
                reasons.append(f"{fill}{c['kind']}: '{c['from']}' -> '{c['to']}' ({c['note']})")
        if "problem" in entry:
            reasons.append("PROBLEM: " + entry["problem"])
        printed = " / ".join(entry["printed"].splitlines())
        out.append(f"| {entry['id']} | `{_cell(printed)}` | {entry['status']} | "
                   f"{_cell('; '.join(reasons))} |")
    out += ["", "## Not audited", ""]
    for item in report["not_audited"]:
        printed = " / ".join(item["printed"].splitlines())
        out.append(f"- {item['id']}: `{printed}`: {' '.join(item['note'].split())}")
    out += ["", "## Derived entries the printed text never shows", ""]
    for name, item in report["unprinted"].items():
        table = load_tables()[name]
        missing, misprinted, total = item["not_shown"], item["misprinted"], item["nonzero"]
        if not missing:
            shown = "all shown"
        elif len(missing) == total:
            shown = "none shown"
        else:
            shown = f"{len(missing)} not shown: {', '.join(missing)}"
        if misprinted:
            shown += f"; {', '.join(misprinted)} only with a misprinted value"
        out.append(f"- {item['listing']} ({table.title}): {total} nonzero entries in the stored "
                   f"triangle, {shown}")
    return "\n".join(out) + "\n"


def generated_markdown() -> str:
    """What was generated: one row per matrix with its prefactor and nonzero count."""
    tables = load_tables()
    out = ["## Generated matrices", "",
           "Element: conical Timoshenko rotor element of Greenhill, Bickford & Nelson (1985), "
           f"{len(raw_tables()['dofs'])} DOF (generated/, regenerated and checked by `make`).", "",
           "| matrix | title | prefactor | nonzero entries (of 144, or 12) |", "|---|---|---|---|"]
    for name, table in tables.items():
        out.append(f"| {name} | {table.title} | {table.constant} l^{table.l_power} / "
                   f"{table.denominator} | {len(table.entries)} |")
    return "\n".join(out) + "\n"
