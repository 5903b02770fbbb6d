"""``redraw``: every figure under the given folders re-rendered from the source data committed beside it, with
no runs present; ``--check`` renders them aside and names each figure whose bytes differ (issue 30).

Each figure kind (its file stem) names the file beside it that holds what it plots and the function that draws
it from that file. A figure without that file is refused, named: a figure nothing can redraw is not reviewable.

Figures are drawn by ``--jobs`` worker processes (default: the CPUs this process may use), forked once matplotlib,
the fonts and the drawing modules are loaded; figures of one kind with byte-identical source data are drawn once.
A redraw writes what it drew to ``<folder>/redrawn.sha256`` (replication/redraw_record.py); ``--check`` draws again
only the figures whose source data, drawing code or libraries changed since, and one of each kind to prove the
record holds on this machine (``--all``: every figure). Where the time goes, measured: docs/redraw.md.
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

from replication import redraw_record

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


def _source_digest(png: Path) -> str:
    """The sha256 of the source data file a figure is drawn from."""
    return redraw_record.digest((png.parent / _kinds()[png.stem][0]).read_bytes())


def redraw(figures: list[Path], jobs: int = 1, record: Path | None = None) -> None:
    """Re-render every figure and its SVG in place, in ``jobs`` processes; with ``record`` (the folder the figures
    were surveyed in), write there the record of what was drawn."""
    from replication.outputs import atomic_path

    drawn = {}
    for png, png_bytes, svg_bytes in rendered(figures, jobs):
        for path, content in ((png, png_bytes), (png.with_suffix(".svg"), svg_bytes)):
            with atomic_path(path) as tmp:
                tmp.write_bytes(content)
        drawn[png] = redraw_record.Drawn(
            _source_digest(png), redraw_record.digest(png_bytes), redraw_record.digest(svg_bytes)
        )
    if record is not None:
        entries = {f"./{png.relative_to(record).as_posix()}": d for png, d in drawn.items()}
        redraw_record.write(record, redraw_record.code_key(), entries)


def recorded(figures: list[Path], record: Path) -> dict[Path, redraw_record.Drawn]:
    """The figures whose source data and drawing code are those ``record``'s folder's record drew them with, and
    what they drew then."""
    key, entries = redraw_record.read(record)
    if key is None or key != redraw_record.code_key():
        return {}
    known = {}
    for png in figures:
        entry = entries.get(f"./{png.relative_to(record).as_posix()}")
        if entry is not None and entry.source == _source_digest(png):
            known[png] = entry
    return known


def check(figures: list[Path], jobs: int = 1, record: Path | None = None) -> tuple[list[Path], int]:
    """(the figures, PNG or SVG, whose committed bytes differ from what their source data draws; how many figures
    were drawn), in ``jobs`` processes. With ``record``, a figure the record still describes is compared with the
    sha256 it drew, once one drawn figure of each such kind gave the recorded bytes (otherwise every one is drawn)."""
    known = recorded(figures, record) if record is not None else {}
    witnesses = {}
    for png in known:
        witnesses.setdefault(png.stem, png)
    drawn = {
        png: pair for png, *pair in rendered([p for p in figures if p not in known or p in witnesses.values()], jobs)
    }
    if any(
        (redraw_record.digest(drawn[png][0]), redraw_record.digest(drawn[png][1])) != (known[png].png, known[png].svg)
        for png in witnesses.values()
    ):  # this machine does not draw what the record says: it proves nothing here
        drawn.update({png: pair for png, *pair in rendered([p for p in figures if p not in drawn], jobs)})
        known = {}
    differ = []
    for png in figures:
        svg = png.with_suffix(".svg")
        if png in drawn:
            pairs = ((png, drawn[png][0]), (svg, drawn[png][1]))
            differ += [path for path, content in pairs if not path.is_file() or path.read_bytes() != content]
        else:
            pairs = ((png, known[png].png), (svg, known[png].svg))
            differ += [
                path for path, sha in pairs if not path.is_file() or redraw_record.digest(path.read_bytes()) != sha
            ]
    return differ, len(drawn)


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("redraw", help="re-render committed figures from their source data", description=__doc__)
    p.add_argument("folders", nargs="*", default=[DEFAULT_ROOT], metavar="FOLDER", help="default: figures")
    p.add_argument(
        "--check", action="store_true", help="do not write: name every figure whose bytes differ (exit 1 if any)"
    )
    p.add_argument(
        "--all", action="store_true", help="with --check: draw every figure, whatever the folder's record says"
    )
    p.add_argument(
        "--jobs", type=int, default=available_cpus(), metavar="N", help="worker processes (default: the CPUs usable)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from replication.errors import RunFileError

    surveyed = []
    for folder in map(Path, args.folders):
        if not folder.is_dir():
            raise RunFileError(f"{folder}: no such figures folder")
        found = survey(folder)
        if not found:
            raise RunFileError(f"{folder}: a figures folder without figures (nothing to redraw)")
        surveyed.append((folder, found))
    if not args.check:
        for folder, figures in surveyed:
            redraw(figures, args.jobs, record=folder)
            print(f"redrew {len(figures)} figure(s) from their source data ({folder / redraw_record.FILE_NAME})")
        return 0
    total = differing = 0
    for folder, figures in surveyed:
        differ, drawn = check(figures, args.jobs, record=None if args.all else folder)
        for path in differ:
            print(f"differs from what its source data draws: {path}")
        total, differing = total + len(figures), differing + len(differ)
        print(f"{folder}: {drawn} drawn, {len(figures) - drawn} compared with {redraw_record.FILE_NAME}")
    print(f"checked {total} figure(s): {differing} differ")
    return 1 if differing else 0
