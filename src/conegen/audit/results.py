"""The audit's typed result: ``AuditReport`` and its parts, each frozen, with ``to_dict()`` (audit.json).

Counts (``summary``, ``summary_by_group``, ``corrections``) and the list of misprints are
derived from the audited lines, so each fact has one home; ``to_dict()`` writes them out.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from fractions import Fraction

from .transcription import GROUPS, STATUSES


@dataclass(frozen=True)
class TextualCorrection:
    """A listed correction of the transcription (``from`` -> ``to``), and whether it is necessary
    (leaving it out fails the line)."""

    kind: str
    from_text: str
    to_text: str
    note: str
    necessary: bool

    @property
    def is_index_glyph(self) -> bool:
        """A letter read as an index digit."""
        return self.kind == "index glyph"

    def to_dict(self) -> dict:
        return {"kind": self.kind, "from": self.from_text, "to": self.to_text, "note": self.note,
                "necessary": self.necessary}


@dataclass(frozen=True)
class SystematicCorrection:
    """The listing's documented transformation (e.g. ``coriolis``: the listing is 2 [N][MT])."""

    transform: str
    note: str

    def to_dict(self) -> dict:
        return {"kind": "systematic", "transform": self.transform, "note": self.note}


@dataclass(frozen=True)
class MisprintArgument:
    """The sum rule that shows a printed member misprinted: it holds for the derived value
    (``derived_satisfies``) and fails for the printed one (``printed_satisfies``)."""

    member: str
    argument: str
    derived_satisfies: bool
    printed_satisfies: bool
    derived: str
    printed: str
    note: str

    @property
    def holds(self) -> bool:
        return self.derived_satisfies and not self.printed_satisfies

    def to_dict(self) -> dict:
        return {"kind": "misprint", "member": self.member, "argument": self.argument,
                "derived_satisfies": self.derived_satisfies, "printed_satisfies": self.printed_satisfies,
                "derived": self.derived, "printed": self.printed, "note": self.note}


Correction = TextualCorrection | SystematicCorrection | MisprintArgument


@dataclass(frozen=True)
class AuditedLine:
    """One transcribed line with its verdict (``status``, one of ``STATUSES``) and its reasons."""

    id: str
    printed: str
    matrix: str  # the listing's matrix, or the line kind for lines without one
    kind: str
    group: str
    reading: str
    corrected_reading: str
    status: str
    corrections: tuple[Correction, ...] = ()
    note: str | None = None
    illegible: str | None = None  # what part is lost and where the reading takes it from
    problem: str | None = None  # why a line is a mismatch

    @property
    def textual_corrections(self) -> tuple[TextualCorrection, ...]:
        return tuple(c for c in self.corrections if isinstance(c, TextualCorrection))

    def to_dict(self) -> dict:
        data = {"id": self.id, "printed": self.printed, "matrix": self.matrix, "kind": self.kind,
                "group": self.group, "reading": self.reading, "corrected_reading": self.corrected_reading,
                "status": self.status, "corrections": [c.to_dict() for c in self.corrections]}
        for key in ("note", "illegible", "problem"):
            if getattr(self, key) is not None:
                data[key] = getattr(self, key)
        return data


@dataclass(frozen=True)
class StatusCounts:
    """Lines (or corrections) counted by status."""

    exact: int
    ocr_corrected: int
    illegible: int
    systematic: int
    misprint: int
    mismatch: int

    @classmethod
    def of(cls, statuses: list[str]) -> StatusCounts:
        """Counts of a list of statuses (each one of ``STATUSES``)."""
        return cls(*(statuses.count(status) for status in STATUSES))

    def count(self, status: str) -> int:
        """The count of a status as ``STATUSES`` names it ('ocr-corrected', ...)."""
        return self.to_dict()[status.replace("-", "_")]

    @property
    def total(self) -> int:
        return sum(self.to_dict().values())

    def to_dict(self) -> dict[str, int]:
        """The counts by field name, in the order of ``STATUSES``."""
        return asdict(self)


@dataclass(frozen=True)
class GroupCounts:
    """The lines of one group (entries, prefactors, shape functions, definitions) by status."""

    group: str
    counts: StatusCounts


@dataclass(frozen=True)
class CorrectionCounts:
    """Textual corrections by the status of their line, the index glyphs among them, and whether
    every one is necessary."""

    total: int
    by_status: StatusCounts
    index_glyph: int
    all_necessary: bool


@dataclass(frozen=True)
class Misprint:
    """A misprinted member: its line, its listing and the argument."""

    line: str
    listing: str
    argument: MisprintArgument

    def to_dict(self) -> dict:
        return {**self.argument.to_dict(), "line": self.line, "listing": self.listing}


@dataclass(frozen=True)
class Listing:
    """A listing with a documented transformation (the transcription's ``[[listing]]``)."""

    matrix: str  # the derived matrix the listing shows
    transform: str  # "coriolis": the listing is P = 2 [N][matrix] (``layouts.derived_entry``)
    note: str  # why the transcription reads it so


@dataclass(frozen=True)
class ContextLine:
    """A transcribed line that is context, not a claim (not audited)."""

    id: str
    printed: str  # the verbatim OCR
    note: str  # what the line is and why nothing is held against it


@dataclass(frozen=True)
class Unprinted:
    """Of one derived matrix: its nonzero entries (stored triangle), those no printed member shows,
    and those shown only with a misprinted value (member texts, e.g. '(6,5)', '{Qc1}')."""

    matrix: str
    listing: str  # how the printed listing shows it, e.g. '2 [N][MT]'
    nonzero: int
    not_shown: tuple[str, ...]
    misprinted: tuple[str, ...]

    def to_dict(self) -> dict:
        return {"listing": self.listing, "nonzero": self.nonzero, "not_shown": list(self.not_shown),
                "misprinted": list(self.misprinted)}


@dataclass(frozen=True)
class LayoutScore:
    """Printed members matched as read (index glyphs only) under one candidate layout."""

    layout: str
    adopted: bool
    matched: int
    members: int
    transformed_matched: int  # of them, in listings with a transform (the MT listing)

    def to_dict(self) -> dict:
        return {"layout": self.layout, "adopted": self.adopted, "matched": self.matched,
                "members": self.members, "MT_matched": self.transformed_matched}


@dataclass(frozen=True)
class PrefactorReading:
    """A listing's scores under one reading of its illegible prefactor line: the read prefactor over
    the derived one, the best plain reading over all layouts, and (adopted layout) the listing read
    as [N][M] and as 2 [N][M]."""

    reading: str
    note: str
    adopted: bool
    ratio: Fraction
    members: int
    plain_best: int
    plain_best_layout: str
    plain_tied: int
    as_n_m: int
    as_two_n_m: int

    def to_dict(self) -> dict:
        return {"reading": self.reading, "note": self.note, "adopted": self.adopted, "ratio": str(self.ratio),
                "members": self.members, "plain_best": self.plain_best,
                "plain_best_layout": self.plain_best_layout, "plain_tied": self.plain_tied,
                "N_M": self.as_n_m, "two_N_M": self.as_two_n_m}


@dataclass(frozen=True)
class PrefactorReadings:
    """Both readings (adopted first) of a listing's illegible prefactor line."""

    line: str
    matrix: str
    readings: tuple[PrefactorReading, ...]

    def to_dict(self) -> dict:
        return {"line": self.line, "matrix": self.matrix, "readings": [r.to_dict() for r in self.readings]}


@dataclass(frozen=True)
class LayoutScores:
    """The DOF layout scoring: the candidates, the adopted layout's score, the best eight, how many
    candidates tie with the adopted one, and the prefactor readings."""

    candidates: int
    adopted: LayoutScore
    best: tuple[LayoutScore, ...]
    tied_with_adopted: int
    prefactor_readings: tuple[PrefactorReadings, ...]

    def to_dict(self) -> dict:
        return {"candidates": self.candidates, "adopted": self.adopted.to_dict(),
                "best": [s.to_dict() for s in self.best], "tied_with_adopted": self.tied_with_adopted,
                "prefactor_readings": [p.to_dict() for p in self.prefactor_readings]}


@dataclass(frozen=True)
class AuditReport:
    """The whole audit: every audited line, the listings, the context lines, the unprinted entries
    and (None when skipped) the layout scores; counts and misprints derived from the lines."""

    entries: tuple[AuditedLine, ...]
    listings: tuple[Listing, ...]
    not_audited: tuple[ContextLine, ...]
    unprinted: tuple[Unprinted, ...]
    layouts: LayoutScores | None

    @property
    def summary(self) -> StatusCounts:
        return StatusCounts.of([e.status for e in self.entries])

    @property
    def summary_by_group(self) -> tuple[GroupCounts, ...]:
        """Per group, in the order of ``GROUPS``."""
        return tuple(GroupCounts(group, StatusCounts.of([e.status for e in self.entries if e.group == group]))
                     for group in dict.fromkeys(GROUPS.values()))

    def group_counts(self, group: str) -> StatusCounts:
        return next(g.counts for g in self.summary_by_group if g.group == group)

    @property
    def corrections(self) -> CorrectionCounts:
        listed = [(e.status, c) for e in self.entries for c in e.textual_corrections]
        return CorrectionCounts(len(listed), StatusCounts.of([status for status, _ in listed]),
                                sum(c.is_index_glyph for _, c in listed), all(c.necessary for _, c in listed))

    @property
    def misprints(self) -> tuple[Misprint, ...]:
        return tuple(Misprint(e.id, e.matrix, c) for e in self.entries for c in e.corrections
                     if isinstance(c, MisprintArgument))

    @property
    def mismatches(self) -> tuple[AuditedLine, ...]:
        return tuple(e for e in self.entries if e.status == "mismatch")

    def counts_dict(self) -> dict:
        """The line counts of ``to_dict()``: ``summary`` and ``summary_by_group``."""
        return {"summary": self.summary.to_dict(),
                "summary_by_group": {g.group: g.counts.to_dict() for g in self.summary_by_group}}

    def to_dict(self) -> dict:
        """The JSON document (audit.json)."""
        data = {"entries": [e.to_dict() for e in self.entries], **self.counts_dict(),
                "corrections": asdict(self.corrections), "misprints": [m.to_dict() for m in self.misprints],
                "listings": [asdict(item) for item in self.listings],
                "not_audited": [asdict(item) for item in self.not_audited],
                "unprinted": {item.matrix: item.to_dict() for item in self.unprinted}}
        if self.layouts is not None:
            data["layouts"] = self.layouts.to_dict()
        return data

    def to_json(self) -> str:
        """``to_dict()`` as the text of audit.json (sorted keys, one space indent, final newline)."""
        return json.dumps(self.to_dict(), indent=1, sort_keys=True) + "\n"
