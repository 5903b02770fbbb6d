"""``diff A [B]``: what changed in the committed figures folders between two git revisions (B: the work tree by
default): every verdict that moved, a count of the changes per figures folder, every number of every table
old -> new (figures' source data aside), and each changed figure as its curves redrawn over the old ones in grey
(where both revisions hold its source data) or else as old | new | pixel difference, in one Markdown report under
results/diff/. ``--fail-on-verdict`` exits 1 where a verdict moved."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "diff", help="numbers, verdicts and figures changed between revisions", description=__doc__
    )
    p.add_argument("old", metavar="A", help="a git revision (or a folder holding the figures tree)")
    p.add_argument("new", metavar="B", nargs="?", default=".", help="a git revision; default: the work tree")
    p.add_argument("--figures", default="figures", help="the figures folder of the repository (default figures)")
    p.add_argument("--tolerance", type=float, default=0.0, help="ignore number changes up to this (default 0)")
    p.add_argument("--out", default="results/diff", help="the report's folder (report.md, images/)")
    p.add_argument("--fail-on-verdict", action="store_true", help="exit 1 when any verdict moved (a CI gate)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import io

    import pandas as pd

    from replication import source_data
    from replication.analysis import curves, table_diff
    from replication.analysis.pixel_diff import side_by_side
    from replication.errors import ConfigError
    from replication.outputs import write_text
    from replication.revisions import Tree

    if args.tolerance < 0:
        raise ConfigError(f"--tolerance: got {args.tolerance}, expected a number >= 0")
    old, new = Tree(args.old), Tree(args.new)
    old_files, new_files = set(old.files(args.figures)), set(new.files(args.figures))
    out = Path(args.out)
    found = {"numbers": [], "verdicts": [], "rows": []}
    figures = []
    both = old_files & new_files
    for path in sorted(both):
        before, after = old.read_bytes(path), new.read_bytes(path)
        if before == after:
            continue
        if path.endswith(source_data.SUFFIX):
            continue  # a figure's plotted values: shown by its figure below, not as numbers
        if path.endswith(".csv"):
            parts = table_diff.compare(
                path, pd.read_csv(io.BytesIO(before)), pd.read_csv(io.BytesIO(after)), args.tolerance
            )
            for key, frame in parts.items():
                found[key].append(frame)
        elif path.endswith(".png"):
            image = out / "images" / path
            source = source_data.path_for(path).as_posix()
            if Path(path).stem in curves.FIGURE_STEMS and source in both:
                overlay(Path(path).stem, old.read_bytes(source), new.read_bytes(source), args.old, image)
                shown = f"new over {args.old} (grey)"
            else:
                side_by_side(before, after, image)
                shown = "old | new | pixel difference"
            figures.append((path, image.relative_to(out).as_posix(), shown))
        elif path.endswith(".svg"):
            figures.append((path, None, None))
    found = {key: pd.concat([table_diff.EMPTY[key], *frames], ignore_index=True) for key, frames in found.items()}
    only = [(p, f"only in {args.old}") for p in sorted(old_files - new_files)]
    only += [(p, f"only in {args.new}") for p in sorted(new_files - old_files)]
    write_text(out / "report.md", table_diff.to_markdown(old.name, new.name, found, figures, only))
    moved = len(found["verdicts"])
    print(
        f"{moved} verdict(s) moved, {len(found['numbers'])} number(s) changed, {len(figures)} figure(s) changed"
        f" -> {out / 'report.md'}"
    )
    return 1 if args.fail_on_verdict and moved else 0


def overlay(stem: str, old_source: bytes, new_source: bytes, old_name: str, out: Path) -> None:
    """The curve figure ``stem`` drawn from its new source data over its old one's curves in grey, saved to ``out``."""
    import io

    from replication import source_data
    from replication.analysis import curves
    from replication.outputs import save_figure

    old, new = (
        source_data.parse(io.BytesIO(data), curves.SOURCE_COLUMNS, f"{name}: {stem}{source_data.SUFFIX}")
        for data, name in ((old_source, old_name), (new_source, "new"))
    )
    figure = curves.draw(new, curves.FIGURE_STEMS[stem], underlay=old, underlay_label=f"{old_name} (grey)")
    out.parent.mkdir(parents=True, exist_ok=True)
    save_figure(figure, out, None)
