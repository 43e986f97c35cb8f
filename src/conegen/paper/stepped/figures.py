"""The figures of Example 2: Figs 5, 6, 7, 9, 10 in the paper's style, and a panel over the lengths."""

from __future__ import annotations

from pathlib import Path

from ...plots import new_figure, save_png
from .comparison import TERMS, SteppedResult

_MARKERS = ("s", "o", "^", "+", "x")

_FIGURES = {"K11": ("5", "STIFFNESS RATIO, Ksc/Kc", "stiffness comparison, term K11"),
            "K12": ("6", "STIFFNESS RATIO, Ksc/Kc", "stiffness comparison, term K12"),
            "K22": ("7", "STIFFNESS RATIO, Ksc/Kc", "stiffness comparison, term K22"),
            "f1": ("9", "FREQUENCY RATIO, fsc/fc", "frequency comparison, first mode"),
            "f2": ("10", "FREQUENCY RATIO, fsc/fc", "frequency comparison, second mode")}


def _draw(axes, result: SteppedResult, term: str) -> None:
    ratio = result.ratio(term)
    for marker, angle, row in zip(_MARKERS, result.angles_deg, ratio):
        axes.plot(result.subelements, row, color="black", linewidth=0.9, marker=marker, fillstyle="none",
                  markersize=6, label=f"- {angle:g} DEG")
    axes.axhline(1.0, color="black", linewidth=0.4, linestyle=":")
    axes.set_xlabel("NUMBER OF SUBELEMENTS")
    axes.set_ylabel(_FIGURES[term][1])
    axes.set_xticks(result.subelements)  # whole numbers of subelements
    axes.yaxis.set_major_formatter("{x:.2f}")
    axes.tick_params(direction="in")


def plot_term(result: SteppedResult, term: str, path) -> Path:
    """One of Figs 5, 6, 7, 9, 10 (``term`` K11, K12, K22, f1, f2) as a PNG, in the paper's style."""
    if term not in _FIGURES:
        raise ValueError(f"term: expected one of {TERMS}, got {term!r}")
    number, _, title = _FIGURES[term]
    figure = new_figure(figsize=(5.5, 4.5))
    axes = figure.add_subplot()
    _draw(axes, result, term)
    axes.legend(title="CONE ANGLE", frameon=False, handlelength=1.0, fontsize=8)
    axes.set_title(f"Fig. {number} (reconstructed, L = {100 * result.length_m:g} cm): {title}", fontsize=9)
    figure.tight_layout()
    return save_png(figure, path)


def plot_figures(result: SteppedResult, directory) -> tuple[Path, ...]:
    """Figs 5, 6, 7, 9, 10 for one result, written as ``fig<N>_<term>.png`` into ``directory``."""
    return tuple(plot_term(result, term, Path(directory) / f"fig{_FIGURES[term][0]}_{term}.png") for term in TERMS)


def plot_lengths(results, path) -> Path:
    """A panel: one row per term (Figs 5, 6, 7, 9, 10), one column per length."""
    results = tuple(results)
    figure = new_figure(figsize=(3.2 * len(results), 2.6 * len(TERMS)))
    grid = figure.subplots(len(TERMS), len(results), squeeze=False)
    for column, result in enumerate(results):
        for row, term in enumerate(TERMS):
            axes = grid[row, column]
            _draw(axes, result, term)
            axes.set_title(f"Fig. {_FIGURES[term][0]} ({term}), L = {100 * result.length_m:g} cm", fontsize=8)
    grid[0, 0].legend(frameon=False, handlelength=1.0, fontsize=7)
    figure.tight_layout()
    return save_png(figure, path)
