"""How well each DOF layout, and each reading of an illegible prefactor, explains the printed entries.

Every candidate layout (``layouts.candidate_layouts``) is applied to the derived
matrices and the printed members that match as read (index glyphs read as digits,
no other correction) are counted. A prefactor line with an alternative reading has
its listing's lines scored under each reading.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

from .checks import check_entry, prefactor_ratio
from .layouts import ADOPTED, CORIOLIS_FACTOR, Layout, candidate_layouts
from .results import LayoutScore, LayoutScores, PrefactorReading, PrefactorReadings
from .transcription import layout_reading

#: Layouts listed in the report, best first.
SHOWN = 8


def _matched(lines: list[dict], layout: Layout, transform: str | None,
             scale: Fraction = Fraction(1)) -> tuple[int, int]:
    """Members matched and members in all, of entry lines as read (``layout_reading``)."""
    checks = [check_entry(layout_reading(line), line["matrix"], layout, transform, scale) for line in lines]
    return sum(c.matched for c in checks), sum(c.total for c in checks)


def _no_step() -> None:
    """The ``step`` of a scoring nobody follows."""


def score_layouts(lines: list[dict], transforms: dict[str, str],
                  step: Callable[[], None] = _no_step) -> list[LayoutScore]:
    """Printed members matched as read (index glyphs only) under every candidate layout
    (``step()`` after each layout)."""
    entries = [line for line in lines if line["kind"] == "entry"]
    scores = []
    for layout in candidate_layouts():
        matched = total = transformed_matched = 0
        for line in entries:
            check = check_entry(layout_reading(line), line["matrix"], layout, transforms.get(line["matrix"]))
            matched += check.matched
            total += check.total
            transformed_matched += check.matched if line["matrix"] in transforms else 0
        scores.append(LayoutScore(layout.name, layout.is_identity, matched, total, transformed_matched))
        step()
    return scores


def _reading_scores(text: str, note: str, adopted: bool, listing: list[dict], matrix: str, transform: str,
                    line_id: str, step: Callable[[], None]) -> PrefactorReading:
    ratio = prefactor_ratio(text, matrix)
    if ratio is None:
        raise ValueError(f"{line_id}: {text!r} is no multiple of the derived prefactor")
    plain = {}
    for layout in candidate_layouts():
        plain[layout.name] = _matched(listing, layout, None, ratio)[0]
        step()
    best = max(plain.values())
    return PrefactorReading(
        reading=text, note=note, adopted=adopted, ratio=ratio, members=_matched(listing, ADOPTED, None, ratio)[1],
        plain_best=best, plain_best_layout=min(name for name, score in plain.items() if score == best),
        plain_tied=sum(score == best for score in plain.values()),
        as_n_m=_matched(listing, ADOPTED, transform, CORIOLIS_FACTOR * ratio)[0],
        as_two_n_m=_matched(listing, ADOPTED, transform, ratio)[0])


def _read_prefactors(lines: list[dict], transforms: dict[str, str]) -> list[dict]:
    """The prefactor lines with an ``alternative`` reading whose matrix has a listing transform."""
    return [line for line in lines if line["kind"] == "prefactor" and "alternative" in line
            and line["matrix"] in transforms]


def layout_steps(lines: list[dict], transforms: dict[str, str]) -> int:
    """The ``step()`` calls of ``layout_scores``: one per candidate layout, for the scores and for
    each of the two readings of every prefactor line ``prefactor_readings`` scores."""
    return len(candidate_layouts()) * (1 + 2 * len(_read_prefactors(lines, transforms)))


def prefactor_readings(lines: list[dict], transforms: dict[str, str],
                       step: Callable[[], None] = _no_step) -> list[PrefactorReadings]:
    """A listing's scores under each reading of its illegible prefactor line.

    For every prefactor line with an ``alternative`` whose matrix has a listing
    transform: per reading, the ratio of the read prefactor to the derived one,
    the best plain reading of the listing over all layouts, and the listing read
    as N M and as 2 N M under the adopted layout (``step()`` after each layout scored).
    """
    out = []
    for line in _read_prefactors(lines, transforms):
        matrix = line["matrix"]
        listing = [e for e in lines if e["kind"] == "entry" and e["matrix"] == matrix]
        readings = [(line["reading"], line["illegible"], True),
                    (line["alternative"]["reading"], line["alternative"]["note"], False)]
        out.append(PrefactorReadings(line["id"], matrix, tuple(
            _reading_scores(text, note, adopted, listing, matrix, transforms[matrix], line["id"], step)
            for text, note, adopted in readings)))
    return out


def layout_scores(lines: list[dict], transforms: dict[str, str],
                  step: Callable[[], None] = _no_step) -> LayoutScores:
    """Every candidate's score, the adopted one's, the best ``SHOWN``, the ties, the prefactor readings
    (``step()`` ``layout_steps`` times, as the work goes)."""
    scores = score_layouts(lines, transforms, step)
    ranked = sorted(scores, key=lambda s: (-s.matched, not s.adopted, s.layout))
    adopted = next(s for s in scores if s.adopted)
    return LayoutScores(candidates=len(scores), adopted=adopted, best=tuple(ranked[:SHOWN]),
                        tied_with_adopted=sum(s.matched == adopted.matched for s in scores),
                        prefactor_readings=tuple(prefactor_readings(lines, transforms, step)))
