"""``redraw``: every figure under the given folders re-rendered from the source data committed beside it, with
no runs present; ``--check`` renders them aside and names each figure whose bytes differ (issue 30).

Each figure kind (its file stem) names the file beside it that holds what it plots and the function that draws
it from that file. A figure without that file is refused, named: a figure nothing can redraw is not reviewable.

Figures are drawn by ``--jobs`` worker processes (default: the CPUs this process may use), forked once matplotlib,
the fonts and the drawing modules are loaded; figures of one kind with byte-identical source data are drawn once.
Where the time goes, measured: docs/redraw.md.
"""

from __future__ import annotations

import argparse
import functools
import gc
import multiprocessing
import os
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

DEFAULT_ROOT = "figures"


@functools.cache
def _kinds() -> dict:
    """figure stem -> (its source data file beside it, the function that draws the figure from that file)."""
    from replication import source_data
    from replication.analysis import (
        critic_adds,
        critic_bench,
        curves,
        diagnostics,
        forest,
        screening,
        team_size,
        verdicts,
    )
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
        "auc_vs_updates": (
            "auc_vs_updates.source.csv",
            lambda path: critic_bench.draw_updates(read(critic_bench, "UPDATES_COLUMNS")(path)),
        ),
        "auc_vs_data": (
            "auc_vs_data.source.csv",
            lambda path: critic_bench.draw_data(read(critic_bench, "DATA_COLUMNS")(path)),
        ),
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


def available_cpus() -> int:
    """The CPUs this process may run on (its affinity where the OS reports one): the default ``--jobs``."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def _in_workers(task: Callable, items: list, jobs: int) -> Iterator:
    """``task`` over ``items`` in ``jobs`` forked processes (in this one for a single job or item), results in
    order; a worker's error is raised here."""
    if jobs <= 1 or len(items) <= 1:
        yield from map(task, items)
        return
    _kinds()  # loaded before the fork: each worker inherits matplotlib, the fonts and the drawing modules
    context = multiprocessing.get_context("fork" if "fork" in multiprocessing.get_all_start_methods() else None)
    gc.freeze()  # ... and their collector never rescans it (about 3% of a worker's time otherwise)
    with context.Pool(min(jobs, len(items))) as pool:
        gc.unfreeze()  # this process collects as before
        yield from pool.imap(task, items, chunksize=1)


def _rendered_bytes(png: Path, scratch: str) -> tuple[bytes, bytes]:
    """The PNG and SVG bytes that the source data beside ``png`` draws (written aside under ``scratch``)."""
    with tempfile.TemporaryDirectory(dir=scratch) as aside:
        out_png, out_svg = Path(aside) / "figure.png", Path(aside) / "figure.svg"
        draw(png, out_png, out_svg)
        return out_png.read_bytes(), out_svg.read_bytes()


def rendered(figures: list[Path], jobs: int = 1) -> Iterator[tuple[Path, bytes, bytes]]:
    """(figure, its PNG bytes, its SVG bytes) as its source data draws them, for every figure, in ``jobs`` processes.

    Figures of one kind whose source data files are byte-identical are drawn once: a figure is drawn from its
    source data alone, so they draw the same bytes (studies share a regime's runs: departures/ and
    critic_takeover/, the episode figures of a regime's showcase model)."""
    kinds = _kinds()
    alike: dict[tuple[str, bytes], list[Path]] = {}
    for png in figures:
        alike.setdefault((png.stem, (png.parent / kinds[png.stem][0]).read_bytes()), []).append(png)
    with tempfile.TemporaryDirectory() as scratch:
        drawn = _in_workers(
            functools.partial(_rendered_bytes, scratch=scratch), [same[0] for same in alike.values()], jobs
        )
        for same, (png_bytes, svg_bytes) in zip(alike.values(), drawn, strict=True):
            for png in same:
                yield png, png_bytes, svg_bytes


def redraw(figures: list[Path], jobs: int = 1) -> None:
    """Re-render every figure and its SVG in place, in ``jobs`` processes."""
    from replication.outputs import atomic_path

    for png, png_bytes, svg_bytes in rendered(figures, jobs):
        for path, content in ((png, png_bytes), (png.with_suffix(".svg"), svg_bytes)):
            with atomic_path(path) as tmp:
                tmp.write_bytes(content)


def check(figures: list[Path], jobs: int = 1) -> list[Path]:
    """The figures (PNG or SVG) whose committed bytes differ from what their source data draws, in ``jobs``
    processes."""
    return [
        committed
        for png, png_bytes, svg_bytes in rendered(figures, jobs)
        for committed, drawn in ((png, png_bytes), (png.with_suffix(".svg"), svg_bytes))
        if not committed.is_file() or committed.read_bytes() != drawn
    ]


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("redraw", help="re-render committed figures from their source data", description=__doc__)
    p.add_argument("folders", nargs="*", default=[DEFAULT_ROOT], metavar="FOLDER", help="default: figures")
    p.add_argument(
        "--check", action="store_true", help="do not write: name every figure whose bytes differ (exit 1 if any)"
    )
    p.add_argument(
        "--jobs", type=int, default=available_cpus(), metavar="N", help="worker processes (default: the CPUs usable)"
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
        redraw(figures, args.jobs)
        print(f"redrew {len(figures)} figure(s) from their source data")
        return 0
    differ = check(figures, args.jobs)
    for path in differ:
        print(f"differs from what its source data draws: {path}")
    print(f"checked {len(figures)} figure(s): {len(differ)} differ")
    return 1 if differ else 0
