"""The whole audit in one call: ``run_audit()`` over the transcription, a typed ``AuditReport``."""

from __future__ import annotations

from collections.abc import Callable

from .classify import audit_line
from .coverage import unprinted
from .results import AuditReport, ContextLine, Listing
from .scoring import layout_scores, layout_steps
from .transcription import listing_transforms, load_transcription


def run_audit(with_layouts: bool = True, progress: Callable[[int, int], None] | None = None) -> AuditReport:
    """Every line's verdict, the unprinted entries and (``with_layouts``) the DOF layout scores;
    ``progress(done, total)`` after each line classified and each layout scored (the
    ``progress(i, total)`` of the analyses' sweeps)."""
    data = load_transcription()
    transforms = listing_transforms(data)
    audited = [line for line in data["line"] if line["kind"] != "context"]
    total = len(audited) + (layout_steps(audited, transforms) if with_layouts else 0)
    done = 0

    def step() -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total)

    entries = []
    for line in audited:
        entries.append(audit_line(line, transforms))
        step()
    return AuditReport(
        entries=tuple(entries),
        listings=tuple(Listing(item["matrix"], item["transform"], item["note"]) for item in data.get("listing", [])),
        not_audited=tuple(ContextLine(line["id"], line["printed"], line["note"])
                          for line in data["line"] if line["kind"] == "context"),
        unprinted=tuple(unprinted(audited, transforms)),
        layouts=layout_scores(audited, transforms, step) if with_layouts else None)
