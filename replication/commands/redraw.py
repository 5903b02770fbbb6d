"""``redraw``: every figure under the given folders re-rendered from the source data committed beside it, with
no runs present; ``--check`` renders them aside and names each figure whose bytes differ (issue 30).

Each figure kind (its file stem) names the file beside it that holds what it plots and the function that draws
it from that file. Figures whose folder has no source data yet (committed before it existed) are listed and left
as they are.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
from pathlib import Path

DEFAULT_ROOT = "figures"


def _kinds() -> dict:
    """figure stem -> (its source data file beside it, the function that draws the figure from that file)."""
    from replication import source_data
    from replication.analysis import critic_adds, curves, diagnostics, forest, screening, team_size, verdicts
    from replication.episodes import figures

    def read(module, columns="SOURCE_COLUMNS"):
        return lambda path: source_data.read(path, getattr(module, columns))

    def curve(kind):
        return lambda path: curves.draw(read(curves)(path), kind)

    return {
        **{stem: (f"{stem}.source.csv", curve(kind)) for stem, kind in curves.FIGURE_STEMS.items()},
        "diagnostics": ("diagnostics.source.csv", lambda path: diagnostics.draw(read(diagnostics)(path))),
        "fig1_episode": (
            "fig1_episode.source.csv",
            lambda path: figures.draw_episode(read(figures, "EPISODE_COLUMNS")(path)),
        ),
        "attention_weights": (
            "attention_weights.source.csv",
            lambda path: figures.draw_attention(read(figures, "ATTENTION_COLUMNS")(path)),
        ),
        "summary_success": ("summary_success.source.csv", lambda path: screening.draw(read(screening)(path))),
        "success_vs_n": ("success_vs_n.source.csv", lambda path: team_size.draw(read(team_size)(path))),
        "verdicts": ("verdicts.csv", lambda path: forest.render(verdicts.read(path))),
        "critic_adds": ("critic_adds.csv", lambda path: critic_adds.render(critic_adds.read(path))),
    }


@dataclasses.dataclass(frozen=True)
class Survey:
    """The figures under a folder: those with their source data beside them, and those without."""

    drawable: list[Path]  # PNG paths
    without_source: list[Path]


def survey(root: str | Path) -> Survey:
    """Every figure (a PNG of a known kind) under ``root``; RunFileError naming a PNG of no known kind."""
    from replication.errors import RunFileError

    kinds, drawable, without = _kinds(), [], []
    for png in sorted(Path(root).rglob("*.png")):
        if png.stem not in kinds:
            raise RunFileError(f"{png}: a figure of no known kind (expected one of {', '.join(kinds)})")
        (drawable if (png.parent / kinds[png.stem][0]).is_file() else without).append(png)
    return Survey(drawable, without)


def draw(png: Path, out_png: Path, out_svg: Path) -> None:
    """The figure ``png`` (and its SVG) drawn from the source data beside it, written to ``out_png``/``out_svg``."""
    from replication.outputs import save_figure

    source, draw_from = _kinds()[png.stem]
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


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("redraw", help="re-render committed figures from their source data", description=__doc__)
    p.add_argument("folders", nargs="*", default=[DEFAULT_ROOT], metavar="FOLDER", help="default: figures")
    p.add_argument(
        "--check", action="store_true", help="do not write: name every figure whose bytes differ (exit 1 if any)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from replication.errors import RunFileError

    surveys = []
    for folder in args.folders:
        if not Path(folder).is_dir():
            raise RunFileError(f"{folder}: no such figures folder")
        found = survey(folder)
        if folder != DEFAULT_ROOT and not found.drawable:
            raise RunFileError(f"{folder}: a figures folder without source data (no figure of it can be redrawn)")
        surveys.append(found)
    drawable = [png for s in surveys for png in s.drawable]
    without = [png for s in surveys for png in s.without_source]
    found_all = Survey(drawable, without)
    if without:
        print(f"{len(without)} figure(s) have no source data yet (their folders predate it), left as they are")
    if not args.check:
        redraw(found_all)
        print(f"redrew {len(drawable)} figure(s) from their source data")
        return 0
    differ = check(found_all)
    for path in differ:
        print(f"differs from what its source data draws: {path}")
    print(f"checked {len(drawable)} figure(s): {len(differ)} differ")
    return 1 if differ else 0
