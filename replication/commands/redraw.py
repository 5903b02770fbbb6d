"""``redraw``: every figure under the given folders as the source data committed beside it draws it, with no runs
present, written in place; ``--check`` writes nothing and names each figure whose bytes differ (issue 30).

Each figure kind (its file stem) names the file beside it that holds what it plots, the function that draws it from
that file and the modules that function reaches. A figure without that file is refused, named: a figure nothing can
redraw is not reviewable.

A redraw writes what it drew to ``<folder>/redrawn.sha256`` (replication/redraw_record.py). Both modes draw only the
figures that record does not vouch for (their source data, committed files or kind's drawing code changed since)
and one figure of each kind to prove the record holds on this machine; ``--all`` draws every figure. Figures are
drawn by ``--jobs`` worker processes (default: the CPUs this process may use), forked once matplotlib, the fonts
and the drawing modules are loaded; figures of one kind with byte-identical source data are drawn once. Where the
time goes, measured: docs/redraw.md.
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
from typing import NamedTuple

from replication import redraw_record

DEFAULT_ROOT = "figures"


class Kind(NamedTuple):
    """A figure kind: the file beside the figure that holds what it plots, the function that draws the figure from
    that file, and the modules that function reaches (what the kind's key in the record covers)."""

    source: str
    draw: Callable
    modules: tuple[str, ...]


@functools.cache
def _kinds() -> dict[str, Kind]:
    """figure stem -> its Kind."""
    from replication import outputs, source_data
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

    def kind(source, draw, *modules):
        return Kind(source, draw, tuple(sorted({m.__name__ for m in (outputs, *modules)})))

    def tidy(stem, module, draw, columns="SOURCE_COLUMNS"):
        """A kind drawn by ``draw`` from ``<stem>.source.csv``, read with ``module``'s ``columns``."""
        read = functools.partial(source_data.read, columns=getattr(module, columns))
        return kind(f"{stem}.source.csv", lambda path: draw(read(path)), module, source_data)

    return {
        **{
            stem: tidy(stem, curves, lambda frame, name=name: curves.draw(frame, name))
            for stem, name in curves.FIGURE_STEMS.items()
        },
        "diagnostics": tidy("diagnostics", diagnostics, diagnostics.draw),
        "fig1_episode": tidy("fig1_episode", figures, figures.draw_episode, "EPISODE_COLUMNS"),
        "attention_weights": tidy("attention_weights", figures, figures.draw_attention, "ATTENTION_COLUMNS"),
        "summary_success": tidy("summary_success", screening, screening.draw),
        "success_vs_n": tidy("success_vs_n", team_size, team_size.draw),
        "verdicts": kind("verdicts.csv", lambda path: forest.render(verdicts.read(path)), forest, verdicts),
        "critic_adds": kind("critic_adds.csv", lambda path: critic_adds.render(critic_adds.read(path)), critic_adds),
        "auc_vs_updates": tidy("auc_vs_updates", critic_bench, critic_bench.draw_updates, "UPDATES_COLUMNS"),
        "auc_vs_data": tidy("auc_vs_data", critic_bench, critic_bench.draw_data, "DATA_COLUMNS"),
    }


def survey(root: str | Path) -> list[Path]:
    """Every figure (a PNG of a known kind) under ``root``; RunFileError naming a PNG of no known kind, or every
    figure without its source data beside it."""
    from replication.errors import RunFileError

    kinds, figures = _kinds(), sorted(Path(root).rglob("*.png"))
    for png in figures:
        if png.stem not in kinds:
            raise RunFileError(f"{png}: a figure of no known kind (expected one of {', '.join(kinds)})")
    missing = [png for png in figures if not (png.parent / kinds[png.stem].source).is_file()]
    if missing:
        named = ", ".join(f"{png} (expected {png.parent / kinds[png.stem].source})" for png in missing)
        raise RunFileError(f"{len(missing)} figure(s) without source data beside them: {named}")
    return figures


def draw(png: Path, out_png: Path, out_svg: Path) -> None:
    """The figure ``png`` (and its SVG) drawn from the source data beside it, written to ``out_png``/``out_svg``."""
    from replication.outputs import save_figure

    kind = _kinds()[png.stem]
    save_figure(kind.draw(png.parent / kind.source), out_png, out_svg)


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
        alike.setdefault((png.stem, (png.parent / kinds[png.stem].source).read_bytes()), []).append(png)
    with tempfile.TemporaryDirectory() as scratch:
        drawn = _in_workers(
            functools.partial(_rendered_bytes, scratch=scratch), [same[0] for same in alike.values()], jobs
        )
        for same, (png_bytes, svg_bytes) in zip(alike.values(), drawn, strict=True):
            for png in same:
                yield png, png_bytes, svg_bytes


def _source_digest(png: Path) -> str:
    """The sha256 of the source data file a figure is drawn from."""
    return redraw_record.digest((png.parent / _kinds()[png.stem].source).read_bytes())


def _kind_key(stem: str) -> str:
    """The record's key of what draws figures of kind ``stem``: its modules' sources and the libraries."""
    return redraw_record.code_key(_kinds()[stem].modules)


def vouched(figures: list[Path], record: Path) -> dict[Path, redraw_record.Drawn]:
    """The figures whose source data and committed PNG and SVG are those ``record``'s folder's record drew, with
    their kind's drawing code as it was then, and what the record says they drew."""
    keys, entries = redraw_record.read(record)
    known = {}
    for png in figures:
        entry = entries.get(f"./{png.relative_to(record).as_posix()}")
        if (
            entry is not None
            and keys.get(png.stem) == _kind_key(png.stem)
            and entry.source == _source_digest(png)
            and all(
                path.is_file() and redraw_record.digest(path.read_bytes()) == sha
                for path, sha in ((png, entry.png), (png.with_suffix(".svg"), entry.svg))
            )
        ):
            known[png] = entry
    return known


def drawn_or_vouched(
    figures: list[Path], jobs: int = 1, record: Path | None = None
) -> tuple[dict[Path, tuple[bytes, bytes]], dict[Path, redraw_record.Drawn]]:
    """({figure: its PNG and SVG bytes} of the figures drawn here, {figure: what it drew} of the rest, which
    ``record``'s folder's record vouches for), in ``jobs`` processes. Without ``record`` every figure is drawn; with
    it, what the record does not vouch for, and one vouched-for figure of each kind: if one draws other bytes than
    the record says, this machine does not bear the record out, and every figure is drawn."""
    known = vouched(figures, record) if record is not None else {}
    witnesses = {}
    for png in known:
        witnesses.setdefault(png.stem, png)
    drawn = {
        png: pair for png, *pair in rendered([p for p in figures if p not in known or p in witnesses.values()], jobs)
    }
    if any(
        (redraw_record.digest(drawn[png][0]), redraw_record.digest(drawn[png][1])) != (known[png].png, known[png].svg)
        for png in witnesses.values()
    ):
        drawn.update({png: pair for png, *pair in rendered([p for p in figures if p not in drawn], jobs)})
    return drawn, {png: entry for png, entry in known.items() if png not in drawn}


def redraw(figures: list[Path], jobs: int = 1, record: Path | None = None, everything: bool = False) -> tuple[int, int]:
    """Every figure and its SVG as its source data draws them, in place, in ``jobs`` processes; with ``record`` (the
    folder the figures were surveyed in) only what its record does not vouch for is drawn (``everything``: all),
    and the record of what was drawn is written there. (figures drawn, files rewritten)."""
    from replication.outputs import atomic_path

    drawn, known = drawn_or_vouched(figures, jobs, None if everything else record)
    rewritten = 0
    for png, (png_bytes, svg_bytes) in drawn.items():
        for path, content in ((png, png_bytes), (png.with_suffix(".svg"), svg_bytes)):
            if not path.is_file() or path.read_bytes() != content:
                with atomic_path(path) as tmp:
                    tmp.write_bytes(content)
                rewritten += 1
        known[png] = redraw_record.Drawn(
            _source_digest(png), redraw_record.digest(png_bytes), redraw_record.digest(svg_bytes)
        )
    if record is not None:
        entries = {f"./{png.relative_to(record).as_posix()}": d for png, d in known.items()}
        redraw_record.write(record, {png.stem: _kind_key(png.stem) for png in figures}, entries)
    return len(drawn), rewritten


def check(figures: list[Path], jobs: int = 1, record: Path | None = None) -> tuple[list[Path], int]:
    """(the figures, PNG or SVG, whose committed bytes differ from what their source data draws; how many figures
    were drawn), in ``jobs`` processes; with ``record``, the figures its record vouches for are not drawn (they
    hold the bytes it recorded, once one drawn figure of each kind bears the record out)."""
    drawn, _ = drawn_or_vouched(figures, jobs, record)
    differ = []
    for png in filter(drawn.__contains__, figures):
        for path, content in zip((png, png.with_suffix(".svg")), drawn[png], strict=True):
            if not path.is_file() or path.read_bytes() != content:
                differ.append(path)
    return differ, len(drawn)


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("redraw", help="re-render committed figures from their source data", description=__doc__)
    p.add_argument("folders", nargs="*", default=[DEFAULT_ROOT], metavar="FOLDER", help="default: figures")
    p.add_argument(
        "--check", action="store_true", help="do not write: name every figure whose bytes differ (exit 1 if any)"
    )
    p.add_argument("--all", action="store_true", help="draw every figure, whatever the folder's record vouches for")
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
            drawn, rewritten = redraw(figures, args.jobs, record=folder, everything=args.all)
            print(
                f"{folder}: {len(figures)} figure(s) as their source data draws them: {drawn} drawn, "
                f"{len(figures) - drawn} as {folder / redraw_record.FILE_NAME} vouches; {rewritten} file(s) rewritten"
            )
        return 0
    total = differing = 0
    for folder, figures in surveyed:
        differ, drawn = check(figures, args.jobs, record=None if args.all else folder)
        for path in differ:
            print(f"differs from what its source data draws: {path}")
        total, differing = total + len(figures), differing + len(differ)
        print(f"{folder}: {drawn} drawn, {len(figures) - drawn} as {redraw_record.FILE_NAME} vouches")
    print(f"checked {total} figure(s): {differing} differ")
    return 1 if differing else 0
