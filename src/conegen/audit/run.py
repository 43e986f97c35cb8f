"""The whole audit in one call: ``run_audit()`` over the transcription, a typed ``AuditReport``."""

from __future__ import annotations

from .classify import audit_line
from .coverage import unprinted
from .results import AuditReport, ContextLine, Listing
from .scoring import layout_scores
from .transcription import listing_transforms, load_transcription


def run_audit(with_layouts: bool = True) -> AuditReport:
    """Every line's verdict, the unprinted entries and (``with_layouts``) the DOF layout scores."""
    data = load_transcription()
    transforms = listing_transforms(data)
    audited = [line for line in data["line"] if line["kind"] != "context"]
    return AuditReport(
        entries=tuple(audit_line(line, transforms) for line in audited),
        listings=tuple(Listing(item["matrix"], item["transform"], item["note"]) for item in data.get("listing", [])),
        not_audited=tuple(ContextLine(line["id"], line["printed"], line["note"])
                          for line in data["line"] if line["kind"] == "context"),
        unprinted=tuple(unprinted(audited, transforms)),
        layouts=layout_scores(audited, transforms) if with_layouts else None)
