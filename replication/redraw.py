"""Every committed figure redrawn from its committed source data alone: no runs, no training (issue 30).

Each figure kind (its file stem) names the file beside it that holds what it plots and the function that draws
it from that file. ``redraw`` re-renders the figures under a folder in place; ``check`` renders them elsewhere
and names each one whose bytes differ from the file on disk, so a stale figure cannot pass unseen.
"""

from __future__ import annotations

import dataclasses
import tempfile
from collections.abc import Callable
from pathlib import Path

from matplotlib.figure import Figure

from replication.errors import RunFileError


def _curve(kind: str) -> Callable[[Path], Figure]:
    def draw(path: Path) -> Figure:
        from replication.analysis import curves, source_data

        return curves.draw(source_data.read(path, curves.SOURCE_COLUMNS), kind)

    return draw


def _diagnostics(path: Path) -> Figure:
    from replication.analysis import diagnostics, source_data

    return diagnostics.draw(source_data.read(path, diagnostics.SOURCE_COLUMNS))


def _episode(path: Path) -> Figure:
    from replication.analysis import source_data
    from replication.episodes import figures

    return figures.draw_episode(source_data.read(path, figures.EPISODE_COLUMNS))


def _attention(path: Path) -> Figure:
    from replication.analysis import source_data
    from replication.episodes import figures

    return figures.draw_attention(source_data.read(path, figures.ATTENTION_COLUMNS))


def _screening(path: Path) -> Figure:
    from replication.analysis import screening, source_data

    return screening.draw(source_data.read(path, screening.SOURCE_COLUMNS))


def _team_size(path: Path) -> Figure:
    from replication.analysis import source_data, team_size

    return team_size.draw(source_data.read(path, team_size.SOURCE_COLUMNS))


def _forest(path: Path) -> Figure:
    from replication.analysis import forest, verdicts

    return forest.render(verdicts.read(path))


def _critic_adds(path: Path) -> Figure:
    from replication.analysis import critic_adds

    return critic_adds.render(critic_adds.read(path))


# figure stem -> (its source data file beside it, the function that draws the figure from that file)
KINDS: dict[str, tuple[str, Callable[[Path], Figure]]] = {
    "fig3_reward": ("fig3_reward.source.csv", _curve("reward")),
    "fig4_steps": ("fig4_steps.source.csv", _curve("steps")),
    "success_rate": ("success_rate.source.csv", _curve("success")),
    "diagnostics": ("diagnostics.source.csv", _diagnostics),
    "fig1_episode": ("fig1_episode.source.csv", _episode),
    "attention_weights": ("attention_weights.source.csv", _attention),
    "summary_success": ("summary_success.source.csv", _screening),
    "success_vs_n": ("success_vs_n.source.csv", _team_size),
    "verdicts": ("verdicts.csv", _forest),
    "critic_adds": ("critic_adds.csv", _critic_adds),
}


@dataclasses.dataclass(frozen=True)
class Survey:
    """The figures under a folder: those with their source data beside them, and those without."""

    drawable: list[Path]  # PNG paths
    without_source: list[Path]


def survey(root: str | Path) -> Survey:
    """Every figure (a PNG of a known kind) under ``root``; RunFileError naming a PNG of no known kind."""
    drawable, without = [], []
    for png in sorted(Path(root).rglob("*.png")):
        if png.stem not in KINDS:
            raise RunFileError(f"{png}: a figure of no known kind (expected one of {', '.join(KINDS)})")
        (drawable if (png.parent / KINDS[png.stem][0]).is_file() else without).append(png)
    return Survey(drawable, without)


def draw(png: Path, out_png: Path, out_svg: Path) -> None:
    """The figure ``png`` (and its SVG) drawn from the source data beside it, written to ``out_png``/``out_svg``."""
    from replication.outputs import save_figure

    source, draw_from = KINDS[png.stem]
    save_figure(draw_from(png.parent / source), out_png, out_svg)


def redraw(survey_: Survey) -> None:
    """Re-render every drawable figure in place."""
    for png in survey_.drawable:
        draw(png, png, png.with_suffix(".svg"))


def check(survey_: Survey) -> list[Path]:
    """The drawable figures (PNG or SVG) whose committed bytes differ from what their source data draws."""
    differ = []
    with tempfile.TemporaryDirectory() as scratch:
        for k, png in enumerate(survey_.drawable):
            out_png, out_svg = Path(scratch) / f"{k}.png", Path(scratch) / f"{k}.svg"
            draw(png, out_png, out_svg)
            for drawn, committed in ((out_png, png), (out_svg, png.with_suffix(".svg"))):
                if not committed.is_file() or drawn.read_bytes() != committed.read_bytes():
                    differ.append(committed)
    return differ
