"""``claims``: every claim of paper/claims.yaml checked against the runs, with verdict, effect size and CI."""

from __future__ import annotations

import argparse

from replication import config
from replication.commands import add_config_argument


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("claims", help="check the paper's claims against the runs", description=__doc__)
    add_config_argument(p)
    p.add_argument("--episodes", required=True, metavar="PATH", help="episodes.parquet written by aggregate")
    p.add_argument("--eval", required=True, metavar="PATH", help="eval.parquet written by aggregate")
    p.add_argument("--claims", required=True, metavar="PATH", help="the claims file (paper/claims.yaml)")
    p.add_argument("--out-md", required=True, metavar="PATH")
    p.add_argument("--out-csv", required=True, metavar="PATH")
    p.add_argument(
        "--runs",
        nargs="+",
        metavar="DIR",
        help="run directories whose provenance.json gives each run's update rounds, for the training-compute "
        "claim (else it is 'not checked')",
    )
    p.add_argument("--reference", metavar="CSV", help="reference.csv (with --runs: the header states held-out success)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    cfg = config.load(args.config, command="claims")
    from replication import departures
    from replication.analysis import aggregate, by_run, claims, claims_file, claims_report
    from replication.outputs import write_text

    claimed = claims_file.load_claims(args.claims)
    episodes, evals = aggregate.load_episodes(args.episodes), aggregate.load_eval(args.eval)
    provenance = None
    if args.runs:  # the training-compute claim reads the runs' recorded update FLOPs: only with --runs
        from replication.checks.compute import with_train_gflop

        provenance = with_train_gflop(aggregate.read_provenance(args.runs), cfg)
    results = claims.check(claimed, episodes, evals, cfg["stats"], provenance)
    heldout_line = None
    if args.reference and args.runs:
        from replication.analysis import heldout

        finals, references = aggregate.load_final_evals(args.runs), aggregate.load_reference(args.reference)
        heldout_line = heldout.sentence(finals, references, cfg["stats"], cfg["variants"])
    markdown = claims_report.to_markdown(
        claimed,
        results,
        cfg["stats"],
        by_run.episode_count(episodes),
        claims.seeds_per_variant(episodes),
        heldout_line,
    )
    write_text(args.out_md, departures.with_note(markdown, cfg["departures"]))
    write_text(args.out_csv, claims_report.to_csv(results))
    counts = results["verdict"].value_counts()
    print(f"{len(results)} claims ({', '.join(f'{n} {v}' for v, n in counts.items())}) -> {args.out_md}")
    return 0
