"""``agree``: does a rerun on another machine agree with the committed results within noise? Per figures folder,
every table1_results.csv metric against the two-sample interval of both CIs, the deterministic references, the
verdicts that differ, and one line of answer (docs: replication.analysis.agreement)."""

from __future__ import annotations

import argparse

TABLES = ("table1_results.csv", "reference.csv", "claims.csv")  # what each folder's comparison reads


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("agree", help="does a rerun agree with the committed results?", description=__doc__)
    p.add_argument("rerun", help="the rerun's figures folder (e.g. figures/ after `snakemake -j2` on that machine)")
    p.add_argument(
        "--against",
        default="HEAD",
        help="the committed side: a git revision (default HEAD) or a folder; its figures live under --figures",
    )
    p.add_argument("--figures", default="figures", help="the figures folder inside the committed side's repository")
    p.add_argument("--out", default="results/agree.md", help="where to write the report (default results/agree.md)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import io
    from pathlib import Path

    import pandas as pd

    from replication.analysis import agreement
    from replication.errors import RunFileError
    from replication.outputs import write_text
    from replication.revisions import Tree

    rerun = Path(args.rerun)
    if not rerun.is_dir():
        raise RunFileError(f"{rerun}: no such folder (the rerun's figures folder)")
    committed = Tree(args.against)
    prefix = "" if committed.folder is not None else f"{args.figures}/"
    metrics, references, verdicts, n_claims = [], [], [], 0
    for table in sorted(rerun.rglob("table1_results.csv")):
        folder = table.parent.relative_to(rerun).as_posix()
        where = "" if folder == "." else f"{folder}/"
        old = {name: committed.read(f"{prefix}{where}{name}") for name in TABLES}
        if old["table1_results.csv"] is None:
            continue
        label = folder if folder != "." else args.figures
        old_table = pd.read_csv(io.StringIO(old["table1_results.csv"]))
        metrics.append(agreement.metric_rows(label, old_table, pd.read_csv(table)))
        if old["reference.csv"] is not None and (table.parent / "reference.csv").is_file():
            old_references = pd.read_csv(io.StringIO(old["reference.csv"]))
            references.append(
                agreement.reference_rows(label, old_references, pd.read_csv(table.parent / "reference.csv"))
            )
        if old["claims.csv"] is not None and (table.parent / "claims.csv").is_file():
            claims_old = pd.read_csv(io.StringIO(old["claims.csv"]))
            verdicts.append(agreement.verdict_rows(label, claims_old, pd.read_csv(table.parent / "claims.csv")))
            n_claims += len(claims_old)
    if not metrics:
        raise RunFileError(f"{rerun}: no table1_results.csv that the committed side ({committed.name}) also has")
    metrics = agreement.with_agreement(pd.concat(metrics, ignore_index=True))
    references = pd.concat([pd.DataFrame(columns=agreement.REFERENCE_COLUMNS), *references], ignore_index=True)
    verdicts = pd.concat([pd.DataFrame(columns=agreement.VERDICT_COLUMNS), *verdicts], ignore_index=True)
    line = agreement.summary_line(metrics, references, verdicts, n_claims)
    sources = {"committed": committed.name, "rerun": str(rerun)}
    write_text(args.out, agreement.to_markdown(metrics, references, verdicts, line, sources))
    print(f"{line} -> {args.out}")
    return 0
