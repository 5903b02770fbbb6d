"""``redraw``: every figure under the given folders re-rendered from the source data committed beside it, with
no runs present; ``--check`` renders them aside and names each figure whose bytes differ (issue 30).

Each figure kind (its file stem) names the file beside it that holds what it plots and the function that draws
it from that file. A figure without that file is refused, named: a figure nothing can redraw is not reviewable.
"""

from __future__ import annotations

import argparse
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


def survey(root: str | Path) -> list[Path]:
    """Every figure (a PNG of a known kind) under ``root``; RunFileError naming a PNG of no known kind, or every
    figure without its source data beside it."""
    from replication.errors import RunFileError

    kinds, figures = _kinds(), sorted(Path(root).rglob("*.png"))
    for png in figures:
        if png.stem not in kinds:
            raise RunFileError(f"{png}: a figure of no known kind (expected one of {', '.join(kinds)})")
    missing = [png for png in figures if not (png.parent / kinds[png.stem][0]).is_file()]
    if missing:
        named = ", ".join(f"{png} (expected {png.parent / kinds[png.stem][0]})" for png in missing)
        raise RunFileError(f"{len(missing)} figure(s) without source data beside them: {named}")
    return figures


def draw(png: Path, out_png: Path, out_svg: Path) -> None:
    """The figure ``png`` (and its SVG) drawn from the source data beside it, written to ``out_png``/``out_svg``."""
    from replication.outputs import save_figure

    source, draw_from = _kinds()[png.stem]
    save_figure(draw_from(png.parent / source), out_png, out_svg)


def redraw(figures: list[Path]) -> None:
    """Re-render every figure in place."""
    for png in figures:
        draw(png, png, png.with_suffix(".svg"))


def check(figures: list[Path]) -> list[Path]:
    """The figures (PNG or SVG) whose committed bytes differ from what their source data draws."""
    differ = []
    with tempfile.TemporaryDirectory() as scratch:
        for k, png in enumerate(figures):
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

    figures = []
    for folder in args.folders:
        if not Path(folder).is_dir():
            raise RunFileError(f"{folder}: no such figures folder")
        found = survey(folder)
        if not found:
            raise RunFileError(f"{folder}: a figures folder without figures (nothing to redraw)")
        figures += found
    if not args.check:
        redraw(figures)
        print(f"redrew {len(figures)} figure(s) from their source data")
        return 0
    differ = check(figures)
    for path in differ:
        print(f"differs from what its source data draws: {path}")
    print(f"checked {len(figures)} figure(s): {len(differ)} differ")
    return 1 if differ else 0
