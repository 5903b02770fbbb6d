"""``critic-bench``: critic designs judged by policy evaluation of a fixed behaviour, in minutes, without SAC
(replication.checks.critic_bench). Writes ``summary.csv`` / ``summary.md`` (one row per critic, design, dataset and
split), ``auc_vs_updates`` and, with ``--data-sizes``, ``auc_vs_data`` (PNG, SVG and source data) into ``--out``;
and ``detour.csv`` / ``detour.md`` for every critic fitted or measured (does Q prefer the scripted controller's
action where the flown one crashes?), ``slope.csv`` / ``slope.md`` for every critic (does Q's slope in the crashing
UAV's action lead toward the scripted one?). ``--exact-rollouts`` writes the behaviour's own Q's gradient at each
pair into ``exact_slope.csv``; this call's critics, and those of later calls into the same ``--out``, are then
compared with it in ``slope_exact.csv`` / ``.md`` (does Q's slope lead where the exact one does?). These four
read the crash window, the last 3 steps before a crash; ``--window-offset K`` reads the window K steps earlier
instead, into ``detour_offsetK.*``, ``slope_offsetK.*``, ``slope_exact_offsetK.*`` and ``exact_slope_offsetK.csv``.
``--argmax-grid G`` also reads each critic's best of G x G actions for the crashing UAV into ``argmax.csv`` / ``.md``
(does a search over its Q turn the way the scripted controller does?); with ``--exact-rollouts`` the behaviour's own
Q of every candidate goes into ``exact_argmax.csv``, and each critic's choice, of this call or a later one, is scored
by what it truly gains (windowed as the others).

With ``train.counterfactual_actions`` (and ``train.counterfactual_horizon``) in the config, every critic is fitted
on the counterfactual branches training would store beside each flown step of the training episodes, the behaviour
flying them on (``replication.checks.critic_bench.counterfactuals``); the references fit the flown steps only.
``--window-branches C`` (with ``--argmax-grid``) also fits on every argmax candidate of every training crash-window
pair flown on to the end C times, and reads the same fits on the training episodes as dataset ``NAME_train`` (scored
by the exact values on those layouts, of ``--exact-rollouts`` or stored): does a critic that saw every candidate order
them there, and does the order carry to the held-out layouts? A design with ``policy_target`` (``--datasets policy``)
fits the target as SAC's critic step takes it, a' drawn from that policy with its entropy term, in place of the
recorded next action: policy evaluation of the policy itself, as in training, with the data held fixed. One with
``demonstrations`` (a ``--scenario`` with ``train.demonstrations``) fits the scripted episodes such a run seeds its
replay with beside the data, and with the scenario's ``sac.demonstration_conservative`` the conservative gap on their
states (the gap needs ``policy_target``): the critic step of that run, not of the competent one.

Rows of an earlier run in ``--out`` with other keys are kept, so designs can be screened one call at a time;
everything is written at the end, so a failed run leaves the folder as it was.
"""

from __future__ import annotations

import argparse
from typing import NamedTuple

DEFAULT_OUT = "figures/critic_bench"
DATASETS = ("mix", "policy")


def _names(text: str) -> list[str]:
    return [t for t in text.split(",") if t]


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("critic-bench", help="screen critic designs by policy evaluation", description=__doc__)
    p.add_argument("--config", action="append", metavar="PATH", help="config files (default config.yaml)")
    p.add_argument("--scenario", default="competent", help="whose training env is flown (default competent)")
    p.add_argument("--variants", type=_names, default=["attention", "baseline"], metavar="A,B")
    p.add_argument(
        "--designs", type=_names, default=["sac"], metavar="D,E+F", help="designs; a+b combines them; '' fits none"
    )
    p.add_argument("--datasets", type=_names, default=["mix"], metavar="mix,policy")
    p.add_argument("--policy-model", metavar="MODEL", help="model.pt whose policy flies the 'policy' dataset")
    p.add_argument("--policy-name", default="policy", metavar="NAME", help="that dataset's name in the outputs")
    p.add_argument(
        "--trained-critic",
        action="append",
        default=[],
        metavar="NAME:MODEL",
        help="also measure a trained run's own critic (its model.pt) on the held-out episodes, as design NAME",
    )
    p.add_argument("--quick", action="store_true", help="the tests' size: a few episodes and updates, small nets")
    p.add_argument("--train-episodes", type=int, help="training layouts (default 400)")
    p.add_argument("--updates", type=int, help="critic updates per fit (default 8000)")
    p.add_argument("--data-sizes", type=lambda t: [int(x) for x in _names(t)], default=[], metavar="100,400,...")
    p.add_argument("--no-references", action="store_true", help="skip the Monte Carlo and classifier references")
    p.add_argument(
        "--exact-rollouts",
        type=int,
        default=0,
        metavar="K",
        help="also measure the behaviour's own Q, by K rollouts from each of the last steps (default 0: not)",
    )
    p.add_argument(
        "--window-offset",
        type=int,
        default=0,
        metavar="K",
        help="read the detour and the slopes K steps before the crash window's last steps (default 0: the last 3)",
    )
    p.add_argument(
        "--argmax-grid",
        type=int,
        default=0,
        metavar="G",
        help="also read each critic's best of G x G own actions for the crashing UAV (default 0: not)",
    )
    p.add_argument(
        "--window-branches",
        type=int,
        default=0,
        metavar="C",
        help="also fit on every argmax candidate of every training crash-window pair, flown on to the end C times, and"
        " read the critics on the training layouts too, as dataset NAME_train (default 0: not; needs --argmax-grid;"
        " the exact values there come from --exact-rollouts or an earlier call's)",
    )
    p.add_argument("--out", default=DEFAULT_OUT, metavar="DIR")
    p.set_defaults(func=run)


def _check(args: argparse.Namespace) -> None:
    """Every argument checked before any work: ConfigError naming the flag, the value and what was expected."""
    from replication.checks.critic_bench import POLICY_TARGET, design_overlay
    from replication.errors import ConfigError
    from replication.variants import VARIANTS

    for variant in args.variants:
        if variant not in VARIANTS:
            raise ConfigError(f"--variants: got {variant!r}, expected one of {', '.join(VARIANTS)}")
    for design in args.designs:
        design_overlay(design)
    for dataset in args.datasets:
        if dataset not in DATASETS:
            raise ConfigError(f"--datasets: got {dataset!r}, expected one of {', '.join(DATASETS)}")
    if "policy" in args.datasets and not args.policy_model:
        raise ConfigError("--datasets: got 'policy', which needs --policy-model (a trained run's model.pt)")
    sampled = [design for design in args.designs if POLICY_TARGET in design.split("+")]
    if sampled and args.datasets != ["policy"]:
        raise ConfigError(
            f"--designs: got {sampled[0]!r}, whose {POLICY_TARGET} draws a' from the policy that flew the data:"
            f" expected --datasets policy alone, got {','.join(args.datasets)}"
        )
    for token in args.trained_critic:
        name, _, model = token.partition(":")
        if not name or not model:
            raise ConfigError(f"--trained-critic: got {token!r}, expected NAME:MODEL (a design name and a model.pt)")
    for size in args.data_sizes:
        if not 2 <= size <= MAX_DATA_SIZE:
            raise ConfigError(f"--data-sizes: got {size}, expected episode counts from 2 to {MAX_DATA_SIZE}")
    if args.exact_rollouts < 0 or args.exact_rollouts == 1:
        raise ConfigError(
            f"--exact-rollouts: got {args.exact_rollouts}, expected 0 (none) or at least 2 rollouts"
            " (the exact gradient's noise is read from two halves of them)"
        )
    if args.argmax_grid < 0 or args.argmax_grid == 1:
        raise ConfigError(
            f"--argmax-grid: got {args.argmax_grid}, expected 0 (none) or at least 2 (a G x G grid over [-1, 1]^2)"
        )
    if args.window_branches < 0 or (args.window_branches and not args.argmax_grid):
        raise ConfigError(
            f"--window-branches: got {args.window_branches}, expected 0, or copies > 0 beside --argmax-grid (the"
            " candidates it flies on)"
        )
    if args.window_offset < 0:
        raise ConfigError(f"--window-offset: got {args.window_offset}, expected 0 or more steps before the crash")
    _check_curve_room(args)
    for flag in ("train_episodes", "updates"):
        value = getattr(args, flag)
        if value is not None and value < 1:
            raise ConfigError(f"--{flag.replace('_', '-')}: got {value}, expected at least 1")


def _check_curve_room(args: argparse.Namespace) -> None:
    """The AUC curves give each design a colour of ``metrics.palette()``: a call whose designs, with those the curves
    in ``--out`` already hold, need more is refused before any work (not at the end, after the fits)."""
    from pathlib import Path

    from replication import source_data
    from replication.analysis import critic_bench as metrics
    from replication.errors import ConfigError

    new, room = set(args.designs) if args.variants else set(), len(metrics.palette())
    curves = {"auc_vs_updates": metrics.UPDATES_COLUMNS}
    if args.data_sizes:
        curves["auc_vs_data"] = metrics.DATA_COLUMNS
    for stem, columns in curves.items() if new else ():
        path = Path(args.out) / f"{stem}.source.csv"
        designs = new | (set(source_data.read(path, columns)["design"]) if path.is_file() else set())
        if len(designs) > room:
            raise ConfigError(
                f"--designs: {len(designs)} designs in {path} with this call's, expected at most {room} (a colour "
                "each): screen them into another --out"
            )


def _load_models(args: argparse.Namespace, cfg):
    """The policy that flies the ``policy`` dataset (None without it) and each ``--trained-critic`` as (name, agent),
    loaded once and checked against the env of the bench's config before any flight: ModelError naming the file, its
    team size and observation size, and the config's."""
    from replication.learn.model import load_model, require_team
    from replication.world.params import EnvParams

    p = EnvParams.from_config(cfg["env"])

    def loaded(path):
        agent = load_model(path)  # ModelError for a missing or unreadable file
        require_team(path, agent, p.n_uavs, p.n_obstacles, p.obs_dim, "give the run's --scenario or --config")
        return agent

    policy = loaded(args.policy_model) if "policy" in args.datasets else None
    named = [token.partition(":") for token in args.trained_critic]
    return policy, [(name, loaded(model)) for name, _, model in named]


MAX_DATA_SIZE = 6400  # episodes: the data curve runs from 100 to 6 400


def _windowed(stem: str, offset: int) -> str:
    """The file stem of an output read in the crash window: ``stem`` for the last steps, ``stem_offsetK`` K earlier."""
    return f"{stem}_offset{offset}" if offset else stem


def _merged(path, new, keys: list[str], columns: list[str]):
    """The rows of ``new`` plus those already at ``path`` whose ``keys`` ``new`` does not have."""
    import pandas as pd

    from replication import source_data

    if not path.is_file():
        return new[columns]
    old = source_data.read(path, columns)
    kept = old.merge(new[keys].drop_duplicates(), on=keys, how="left", indicator=True)
    return pd.concat([old[(kept["_merge"] == "left_only").to_numpy()], new[columns]], ignore_index=True)


class Flown(NamedTuple):
    """What the bench's behaviours flew, by dataset name: (training episodes, held-out episodes); the behaviour; the
    transitions not flown beside its training episodes (``train.counterfactual_actions``' and ``--window-branches``');
    the split its read episodes were flown on; the trained agent that flew it, for ``policy_target`` designs."""

    datasets: dict
    behaviours: dict
    branched: dict
    splits: dict
    policies: dict


def _datasets(args: argparse.Namespace, cfg, sizes, policy=None) -> Flown:
    """Every dataset flown (``policy``, the loaded ``--policy-model``, flies the ``policy`` one); with
    ``--window-branches``, each also as NAME_train, read on its own training episodes."""
    from replication.checks import critic_bench

    flown = max([sizes.train_episodes, *args.data_sizes])
    found = Flown({}, {}, {}, {}, {})
    datasets, behaviours, branched, splits, policies = found
    for dataset in args.datasets:
        name = args.policy_name if dataset == "policy" else dataset
        splits[name] = "heldout"
        if dataset == "mix":
            behaviour = critic_bench.controller_mix(cfg)
        else:
            behaviour, policies[name] = critic_bench.trained_policy(cfg, policy), policy
        train = critic_bench.collect(cfg, behaviour, "train", flown)
        datasets[name] = (train, critic_bench.collect(cfg, behaviour, "heldout", sizes.heldout_episodes))
        behaviours[name] = behaviour
        print(f"{dataset}: {train.count} training episodes ({len(train.obs)} transitions) flown")
        counterfactual = critic_bench.counterfactuals(cfg, behaviour, train, "train")
        if counterfactual is not None:
            branched[name] = counterfactual
            print(f"{dataset}: {len(counterfactual.obs)} counterfactual transitions beside them, fitted on")
        if args.window_branches:
            window = critic_bench.window_branches(
                cfg, behaviour, train, "train", args.window_branches, args.argmax_grid
            )
            branched[name] = window if counterfactual is None else counterfactual.joined(window)
            print(f"{dataset}: {len(window.obs)} transitions of the crash windows' candidates flown on, fitted on")
            own = f"{name}_train"  # the same fits, read where they were fitted
            datasets[own], behaviours[own], branched[own] = (
                (train, train.first(sizes.train_episodes)),
                behaviour,
                branched[name],
            )
            splits[own] = "train"
            if name in policies:
                policies[own] = policy
    return found


def _exact_rows(cfg, behaviour, name: str, heldout, rollouts: int, offset: int, grid: int, split: str):
    """The ``exact_q`` reference's summary rows, read rows, gradient and candidate values for one dataset (its read
    episodes flown on ``split``'s layouts), reported as measured."""
    from replication.analysis import critic_bench as metrics
    from replication.checks import critic_bench

    measured = critic_bench.measure_exact(cfg, behaviour, name, heldout, rollouts, offset, grid, split)
    rows, seconds = measured[0], measured[-1]
    print(
        f"{name} behaviour exact_q ({rollouts} rollouts): held-out {metrics.describe(rows.iloc[0])} ({seconds:.0f} s)"
    )
    return measured[:-1]


def _exact_references(
    cfg, datasets: dict, behaviours: dict, splits: dict, rollouts: int, offset: int, grid: int, out
) -> tuple[dict, dict, dict]:
    """({dataset: the exact reference's rows, gradient and candidate values} measured now, with ``rollouts``;
    {dataset: exact gradient} and {dataset: exact candidate values} of those and of the datasets an earlier call into
    ``out`` measured them for): first, so that every critic is compared with its own dataset's."""
    exact = {
        n: _exact_rows(cfg, behaviours[n], n, held, rollouts, offset, grid, splits[n])
        for n, (_, held) in datasets.items()
        if rollouts
    }
    unmeasured = {n: d for n, d in datasets.items() if n not in exact}
    stored = _stored_gradients(out / f"{_windowed('exact_slope', offset)}.csv", cfg, unmeasured, offset)
    gradients = stored | {n: gradient for n, (_, _, gradient, _) in exact.items()}
    values = {n: v for n, (_, _, _, v) in exact.items() if v is not None}
    if grid:
        path = out / f"{_windowed('exact_argmax', offset)}.csv"
        values = _stored_candidates(path, cfg, unmeasured, offset, grid) | values
    return exact, gradients, values


EXACT_ARGMAX_COLUMNS = ["dataset", "heldout_episodes", "row", "uav", "rollouts", "grid", "candidate", "q"]
# q: the candidate's exact value, the mean of the even and the odd rollouts' halves (``exact_candidates``)


def _candidate_rows(name: str, cfg, heldout, values, rollouts: int, offset: int, grid: int):
    """exact_argmax.csv's rows of one dataset: the behaviour's own Q of each candidate at each crash-window pair,
    keyed by row, UAV and candidate (0 the flown action, then ``action_grid``'s order)."""
    import numpy as np
    import pandas as pd

    from replication.checks import critic_bench

    rows, uavs, _ = critic_bench.detour_pairs(cfg, heldout, offset)
    count = values.shape[1]
    columns = {"dataset": name, "heldout_episodes": heldout.count, "row": np.repeat(rows, count)}
    columns |= {"uav": np.repeat(uavs, count), "rollouts": rollouts, "grid": grid}
    return pd.DataFrame({**columns, "candidate": np.tile(np.arange(count), len(rows)), "q": values.reshape(-1)})


def _stored_candidates(path, cfg, datasets: dict, offset: int, grid: int) -> dict:
    """{dataset: exact candidate values (P, 1 + grid^2)} from an earlier call's ``exact_argmax.csv`` in ``--out``, for
    each dataset whose held-out episodes, crash-window pairs and grid it was measured on."""
    from replication.checks import critic_bench

    count = critic_bench.candidate_count(grid)
    found = _stored_per_pair(path, EXACT_ARGMAX_COLUMNS, cfg, datasets, offset, count, lambda t: t["grid"] == grid)
    for name in found:
        print(f"{name}: critics' argmax scored by the exact values in {path}")
    return {name: mine["q"].to_numpy().reshape(-1, count) for name, mine in found.items()}


def _stored_per_pair(path, columns: list[str], cfg, datasets: dict, offset: int, per_pair: int = 1, where=None):
    """{dataset: its rows of the table at ``path``} for each dataset whose held-out episodes and crash-window pairs
    (``detour_pairs``, in order, ``per_pair`` rows each) it was measured on; ``where``: a row filter applied first.
    How a later call reuses an exact reference stored by an earlier one."""
    import numpy as np

    from replication import source_data
    from replication.checks import critic_bench

    if not path.is_file():
        return {}
    stored, found = source_data.read(path, columns), {}
    stored = stored if where is None else stored[where(stored)]
    for name, (_, heldout) in datasets.items():
        mine = stored[(stored["dataset"] == name) & (stored["heldout_episodes"] == heldout.count)]
        rows, uavs, _ = critic_bench.detour_pairs(cfg, heldout, offset)
        first, sized = mine.iloc[::per_pair], len(rows) and len(mine) == len(rows) * per_pair
        if sized and np.array_equal(first["row"], rows) and np.array_equal(first["uav"], uavs):
            found[name] = mine
    return found


EXACT_GRADIENT_COLUMNS = ["dataset", "heldout_episodes", "row", "uav", "rollouts", "d_speed_change", "d_turn_rate"]


def _gradient_rows(name: str, cfg, heldout, gradient, rollouts: int, offset: int):
    """exact_slope.csv's rows of one dataset: the exact gradient at each crash-window pair, keyed by row and UAV."""
    import pandas as pd

    from replication.checks import critic_bench

    rows, uavs, _ = critic_bench.detour_pairs(cfg, heldout, offset)
    columns = {"dataset": name, "heldout_episodes": heldout.count, "row": rows, "uav": uavs, "rollouts": rollouts}
    return pd.DataFrame({**columns, "d_speed_change": gradient[:, 0], "d_turn_rate": gradient[:, 1]})


def _stored_gradients(path, cfg, datasets: dict, offset: int) -> dict:
    """{dataset: exact gradient} from an earlier ``--exact-rollouts`` run's ``exact_slope.csv`` in ``--out``, for
    each dataset whose held-out episodes and crash-window pairs it was measured on: a design screened on its own
    call is compared with the same exact slope."""
    found = _stored_per_pair(path, EXACT_GRADIENT_COLUMNS, cfg, datasets, offset)
    for name, mine in found.items():
        count = mine["rollouts"].iloc[0]
        print(f"{name}: critics' slopes compared with the exact one in {path} ({count} rollouts)")
    return {name: mine[["d_speed_change", "d_turn_rate"]].to_numpy() for name, mine in found.items()}


def _slope_texts(out, slopes: list, gradients: list, offset: int) -> dict[str, str]:
    """slope.csv/.md (where each critic's slope in the action leads, the exact reference's too), slope_exact.csv/.md
    (whether it leads where the exact one does) and exact_slope.csv (the exact gradients, for later calls' critics),
    each merged with what ``out`` holds; only those this call has rows for; named for the window (``_windowed``)."""
    import pandas as pd

    from replication import source_data
    from replication.analysis import critic_bench as metrics

    keys, texts = ["critic", "design", "dataset"], {}
    slope, agreement, gradient = (_windowed(stem, offset) for stem in ("slope", "slope_exact", "exact_slope"))
    if slopes:
        table = _merged(out / f"{slope}.csv", pd.concat(slopes, ignore_index=True), keys, metrics.SLOPE_COLUMNS)
        texts |= {f"{slope}.csv": source_data.text(table), f"{slope}.md": metrics.slope_markdown(table)}
    agreements = [t[t["exact_cos"].notna()] for t in slopes]
    if any(len(t) for t in agreements):
        new = pd.concat(agreements, ignore_index=True)
        table = _merged(out / f"{agreement}.csv", new, keys, metrics.AGREEMENT_COLUMNS)
        texts[f"{agreement}.csv"] = source_data.text(table)
        texts[f"{agreement}.md"] = metrics.agreement_markdown(table)
    if gradients:
        new = pd.concat(gradients, ignore_index=True)
        texts[f"{gradient}.csv"] = source_data.text(
            _merged(out / f"{gradient}.csv", new, ["dataset"], EXACT_GRADIENT_COLUMNS)
        )
    return texts


def _summary_texts(out, summary, detours: list, offset: int):
    """(the summary merged with what ``out`` holds, {summary.csv/.md and, where any critic was read, detour.csv/.md
    (windowed): the preference for the scripted action}) of this call's rows."""
    import pandas as pd

    from replication import source_data
    from replication.analysis import critic_bench as metrics

    keys = ["critic", "design", "dataset"]
    summary = _merged(out / "summary.csv", summary, [*keys, "split"], metrics.SUMMARY_COLUMNS)
    texts = {"summary.csv": source_data.text(summary), "summary.md": metrics.summary_markdown(summary)}
    if detours:
        stem = _windowed("detour", offset)
        detour = _merged(out / f"{stem}.csv", pd.concat(detours, ignore_index=True), keys, metrics.DETOUR_COLUMNS)
        texts |= {f"{stem}.csv": source_data.text(detour), f"{stem}.md": metrics.detour_markdown(detour)}
    return summary, texts


def _argmax_texts(out, reads: list, candidates: list, offset: int) -> dict[str, str]:
    """argmax.csv/.md (where each critic's best candidate leads and what it truly gains) and exact_argmax.csv (the
    behaviour's own Q of each candidate, for later calls' critics), merged with what ``out`` holds; windowed."""
    import pandas as pd

    from replication import source_data
    from replication.analysis import critic_bench as metrics

    argmax, exact = _windowed("argmax", offset), _windowed("exact_argmax", offset)
    keys, texts = ["critic", "design", "dataset"], {}
    new = [t[t["argmax_moves"].notna()] for t in reads]
    if any(len(t) for t in new):
        table = _merged(out / f"{argmax}.csv", pd.concat(new, ignore_index=True), keys, metrics.ARGMAX_COLUMNS)
        texts |= {f"{argmax}.csv": source_data.text(table), f"{argmax}.md": metrics.argmax_markdown(table)}
    if candidates:
        new = pd.concat(candidates, ignore_index=True)
        texts[f"{exact}.csv"] = source_data.text(_merged(out / f"{exact}.csv", new, ["dataset"], EXACT_ARGMAX_COLUMNS))
    return texts


def _curves(out, by_updates, by_data, texts: dict) -> dict:
    """{stem: figure} of the AUC curves this call has points for, merged with what ``out`` holds, their source data
    put in ``texts``: drawn before anything is written, so a figure that cannot be drawn leaves the folder as it was.
    """
    from replication import source_data
    from replication.analysis import critic_bench as metrics

    keys, figures = ["critic", "design", "dataset"], {}
    if len(by_updates):  # nothing was fitted when only trained critics were measured
        by_updates = _merged(out / "auc_vs_updates.source.csv", by_updates, keys, metrics.UPDATES_COLUMNS)
        texts["auc_vs_updates.source.csv"], source = source_data.read_back(by_updates, metrics.UPDATES_COLUMNS)
        figures["auc_vs_updates"] = metrics.draw_updates(source)
    if len(by_data):
        by_data = _merged(out / "auc_vs_data.source.csv", by_data, [*keys, "episodes"], metrics.DATA_COLUMNS)
        texts["auc_vs_data.source.csv"], source = source_data.read_back(by_data, metrics.DATA_COLUMNS)
        figures["auc_vs_data"] = metrics.draw_data(source)
    return figures


def _sizes(args: argparse.Namespace):
    """The bench's size: ``--quick``'s or the full one, with ``--train-episodes`` and ``--updates`` applied."""
    import dataclasses

    from replication.checks import critic_bench

    sizes = critic_bench.QUICK if args.quick else critic_bench.Sizes()
    return dataclasses.replace(
        sizes,
        **({"train_episodes": args.train_episodes} if args.train_episodes else {}),
        **({"updates": args.updates, "curve_every": max(1, args.updates // 8)} if args.updates else {}),
    )


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    import pandas as pd
    import torch

    from replication import config
    from replication.checks import critic_bench
    from replication.outputs import save_figure, write_text

    _check(args)
    main = config.load(args.config or ["config.yaml"])
    cfg = config.scenario_config(main, args.scenario)
    for design in args.designs:  # what the scenario's config cannot fit is refused before any flight
        critic_bench.check_design(cfg, design)
    policy, trained_critics = _load_models(args, cfg)
    sizes = _sizes(args)
    torch.set_num_threads(1)  # as in training: the bits do not depend on the machine's core count
    datasets, behaviours, branched, splits, policies = _datasets(args, cfg, sizes, policy)
    rollouts, offset, grid, out = args.exact_rollouts, args.window_offset, args.argmax_grid, Path(args.out)
    exact, gradients, values = _exact_references(cfg, datasets, behaviours, splits, rollouts, offset, grid, out)
    summary, by_updates, by_data, fitted_detours = critic_bench.run(
        cfg,
        args.variants,
        args.designs,
        datasets,
        sizes,
        args.data_sizes,
        references=not args.no_references,
        exact_gradients=gradients,
        window_offset=offset,
        grid=grid,
        exact_values=values,
        counterfactual=branched,
        policies=policies,
    )
    trained = [
        critic_bench.measure_trained(agent, name, cfg, datasets, gradients, offset, grid, values)
        for name, agent in trained_critics
    ]
    measured = trained + [(rows, read) for rows, read, _, _ in exact.values()]
    summary = pd.concat([summary, *(rows for rows, _ in measured)], ignore_index=True)
    detours = [table for table in [fitted_detours, *(table for _, table in measured)] if len(table)]
    summary, texts = _summary_texts(out, summary, detours, offset)
    slopes = [t for t in [fitted_detours, *(table for _, table in trained)] if len(t)]
    slopes += [read for _, read, _, _ in exact.values()]
    fresh = [_gradient_rows(n, cfg, datasets[n][1], gradients[n], rollouts, offset) for n in exact]
    texts |= _slope_texts(out, slopes, fresh, offset)
    if grid:
        fresh = [_candidate_rows(n, cfg, datasets[n][1], values[n], rollouts, offset, grid) for n in exact]
        texts |= _argmax_texts(out, slopes, fresh, offset)
    figures = _curves(out, by_updates, by_data, texts)  # drawn before anything is written
    for name, text in texts.items():
        write_text(out / name, text)
    for stem, fig in figures.items():
        save_figure(fig, out / f"{stem}.png", out / f"{stem}.svg")
    print(f"critic bench: {len(summary)} rows -> {out}/summary.csv")
    return 0
