"""aggregate, figure, table and claims on real smoke-trained runs (2 variants x 2 seeds, see conftest.smoke_runs)."""

import hashlib
import importlib
import shutil
import struct
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from replication import cli
from replication.analysis import aggregate, claims, claims_file, table
from replication.commands import aggregate as aggregate_cmd
from replication.commands import claims as claims_cmd
from replication.commands import figures as figures_cmd
from replication.commands import table as table_cmd
from replication.contracts import EPISODE_COLUMNS, EVAL_COLUMNS
from replication.errors import RunFileError

ROOT = Path(__file__).resolve().parent.parent
SMOKE = ["--config", str(ROOT / "config.yaml"), "--config", str(ROOT / "tests" / "smoke.yaml")]
CLAIMS = ROOT / "paper" / "claims.yaml"


def run_command(module, argv):
    """``python -m replication ...`` in this process, through ``cli.main`` (which turns errors into status 2)."""
    assert importlib.import_module(cli.COMMANDS[argv[0]]) is module
    return cli.main(argv)


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def run_dirs(smoke_runs) -> list[str]:
    return [str(d) for d in smoke_runs.values()]


@pytest.fixture(scope="module")
def tables(smoke_runs, tmp_path_factory):
    out = tmp_path_factory.mktemp("aggregated")
    episodes, evals = out / "episodes.parquet", out / "eval.parquet"
    argv = ["aggregate", "--runs", *run_dirs(smoke_runs), "--episodes-out", str(episodes), "--eval-out", str(evals)]
    assert run_command(aggregate_cmd, argv) == 0
    return episodes, evals


# ---------------------------------------------------------------------------------------------- aggregate
def test_aggregate_makes_one_row_per_variant_seed_episode(smoke_runs, smoke_cfg, tables):
    episodes = pd.read_parquet(tables[0])
    evals = pd.read_parquet(tables[1])
    n = smoke_cfg["sac"]["episodes"]
    assert list(episodes.columns) == EPISODE_COLUMNS and list(evals.columns) == EVAL_COLUMNS
    assert len(episodes) == len(smoke_runs) * n
    assert not episodes.duplicated(["variant", "seed", "episode"]).any()
    assert not evals.duplicated(["variant", "seed", "episode"]).any()
    assert episodes.equals(episodes.sort_values(["variant", "seed", "episode"]).reset_index(drop=True))
    assert set(episodes.groupby(["variant", "seed"]).size()) == {n}
    per_run_evals = -(-n // smoke_cfg["train"]["eval_every"])
    assert len(evals) == len(smoke_runs) * per_run_evals
    # the values are the run files' values, bit for bit
    for (variant, seed), run_dir in smoke_runs.items():
        mine = episodes[(episodes["variant"] == variant) & (episodes["seed"] == seed)].reset_index(drop=True)
        source = pd.read_csv(run_dir / "episodes.csv")
        for column in ("return", "steps", "success", "coverage", "critic_loss"):
            np.testing.assert_array_equal(mine[column].to_numpy(), source[column].to_numpy())
    assert episodes["seed"].dtype == np.int64 and episodes["return"].dtype == np.float64


def test_aggregate_is_byte_deterministic_whatever_the_run_order(smoke_runs, tables, tmp_path):
    argv = ["aggregate", "--runs", *reversed(run_dirs(smoke_runs))]
    argv += ["--episodes-out", str(tmp_path / "e.parquet"), "--eval-out", str(tmp_path / "v.parquet")]
    assert run_command(aggregate_cmd, argv) == 0
    assert digest(tmp_path / "e.parquet") == digest(tables[0])
    assert digest(tmp_path / "v.parquet") == digest(tables[1])
    import pyarrow.parquet as pq

    assert b"pandas" not in (pq.read_schema(tables[0]).metadata or {})


def _broken_copy(smoke_runs, tmp_path) -> Path:
    for (variant, seed), src in smoke_runs.items():
        shutil.copytree(src, tmp_path / "runs" / variant / f"seed{seed}")
    return tmp_path / "runs" / "baseline" / "seed1"


def _edit_csv(path: Path, column: str, line: int, value: str) -> None:
    rows = [r.split(",") for r in path.read_text().splitlines()]
    rows[line - 1][rows[0].index(column)] = value
    path.write_text("\n".join(",".join(r) for r in rows) + "\n")


BREAKAGES = {
    "missing eval.csv": (lambda d: (d / "eval.csv").unlink(), ["eval.csv", "missing"]),
    "missing episodes.csv": (lambda d: (d / "episodes.csv").unlink(), ["episodes.csv", "missing"]),
    "dropped column": (
        lambda d: (d / "episodes.csv").write_text(
            "\n".join(",".join(r.split(",")[:-1]) for r in (d / "episodes.csv").read_text().splitlines()) + "\n"
        ),
        ["episodes.csv", "missing column(s) attention_entropy"],
    ),
    "text in steps": (lambda d: _edit_csv(d / "episodes.csv", "steps", 3, "abc"), ["episodes.csv", "steps", "line 3"]),
    "unknown outcome": (
        lambda d: _edit_csv(d / "episodes.csv", "outcome", 2, "crashed"),
        ["episodes.csv", "outcome", "crashed"],
    ),
    "success rate above 1": (lambda d: _edit_csv(d / "eval.csv", "success_rate", 2, "1.5"), ["eval.csv", "success"]),
    "empty file": (lambda d: (d / "eval.csv").write_text(""), ["eval.csv", "not a readable CSV"]),
    "gap in episodes": (lambda d: _edit_csv(d / "episodes.csv", "episode", 4, "9"), ["episodes.csv", "numbered"]),
}


@pytest.mark.parametrize("breakage", list(BREAKAGES))
def test_missing_or_malformed_run_file_is_a_clear_error_and_writes_nothing(smoke_runs, tmp_path, capsys, breakage):
    broken = _broken_copy(smoke_runs, tmp_path)
    damage, expected = BREAKAGES[breakage]
    damage(broken)
    out = tmp_path / "results"
    dirs = sorted(str(p) for p in (tmp_path / "runs").glob("*/seed*"))
    argv = ["aggregate", "--runs", *dirs, "--episodes-out", str(out / "e.parquet")]
    argv += ["--eval-out", str(out / "v.parquet")]
    assert run_command(aggregate_cmd, argv) == 2
    err = capsys.readouterr().err
    assert str(broken) in err
    for fragment in expected:
        assert fragment in err
    assert not out.exists() or not any(out.iterdir())


def test_the_same_run_given_twice_is_refused(smoke_runs):
    first = next(iter(smoke_runs.values()))
    with pytest.raises(RunFileError, match="already read"):
        aggregate.aggregate([first, first])


# ---------------------------------------------------------------------------------------------- figures
def _png_dpi(path: Path) -> float:
    data = path.read_bytes()
    at = data.index(b"pHYs")
    x_per_metre = struct.unpack(">I", data[at + 4 : at + 8])[0]
    return x_per_metre * 0.0254


@pytest.mark.parametrize("kind", ["reward", "steps", "success"])
def test_figures_rerendered_are_byte_identical_and_non_trivial(tables, tmp_path, kind):
    outputs = []
    for k in range(2):
        png, svg = tmp_path / f"{kind}{k}.png", tmp_path / f"{kind}{k}.svg"
        argv = ["figure", *SMOKE, "--kind", kind, "--episodes", str(tables[0]), "--out-png", str(png)]
        assert run_command(figures_cmd, [*argv, "--out-svg", str(svg)]) == 0
        outputs.append((png, svg))
    (png0, svg0), (png1, svg1) = outputs
    assert png0.read_bytes() == png1.read_bytes()
    assert svg0.read_bytes() == svg1.read_bytes()
    assert png0.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png0.stat().st_size > 20_000
    assert _png_dpi(png0) >= 149.9
    assert b"Software" not in png0.read_bytes()
    text = svg0.read_text()
    assert text.startswith("<?xml") and text.count("<path") > 20 and "<dc:date>" not in text
    # two variants drawn, each as a line and a band: the two line styles of the paper's scheme
    assert "stroke: #1f4fbf" in text and "stroke: #d62728" in text and "stroke-dasharray" in text


def test_figure_of_a_missing_table_is_an_error(tmp_path, capsys):
    argv = ["figure", *SMOKE, "--kind", "reward", "--episodes", str(tmp_path / "none.parquet")]
    argv += ["--out-png", str(tmp_path / "f.png"), "--out-svg", str(tmp_path / "f.svg")]
    assert run_command(figures_cmd, argv) == 2
    assert "none.parquet" in capsys.readouterr().err
    assert not (tmp_path / "f.png").exists()


# ---------------------------------------------------------------------------------------------- table
def test_table_csv_has_exact_columns_and_seed_counts(tables, smoke_cfg, tmp_path):
    md, csv = tmp_path / "t.md", tmp_path / "t.csv"
    argv = ["table", *SMOKE, "--episodes", str(tables[0]), "--eval", str(tables[1])]
    assert run_command(table_cmd, [*argv, "--out-md", str(md), "--out-csv", str(csv)]) == 0
    frame = pd.read_csv(csv)
    assert list(frame.columns) == ["variant", "metric", "mean", "ci_low", "ci_high", "n_seeds"]
    required = {
        "success_rate_last100",
        "return_last100",
        "steps_last100",
        "collision_rate_last100",
        "final_eval_success_rate",
        "coverage_last100",
    }
    assert set(frame["variant"]) == {"attention", "baseline"}
    for variant in ("attention", "baseline"):
        assert required <= set(frame[frame["variant"] == variant]["metric"])
    assert set(frame["n_seeds"]) == {len(smoke_cfg["seeds"])}
    assert (frame["ci_low"] <= frame["mean"] + 1e-9).all() and (frame["mean"] <= frame["ci_high"] + 1e-9).all()
    text = md.read_text()
    first, last = table.last_window(smoke_cfg["sac"]["episodes"])
    assert f"episodes {first}\u2013{last}" in text
    assert "## attention" in text and "## baseline" in text and "attention \u2212 baseline" in text
    assert "P(attention better)" in text
    # deterministic bytes
    md2, csv2 = tmp_path / "t2.md", tmp_path / "t2.csv"
    assert run_command(table_cmd, [*argv, "--out-md", str(md2), "--out-csv", str(csv2)]) == 0
    assert md.read_bytes() == md2.read_bytes() and csv.read_bytes() == csv2.read_bytes()


def test_table_values_match_a_direct_computation(tables, smoke_cfg):
    episodes = aggregate.load_episodes(tables[0])
    results = table.compute(episodes, aggregate.load_eval(tables[1]), smoke_cfg["stats"], smoke_cfg["variants"])
    first, last = table.last_window(smoke_cfg["sac"]["episodes"])
    window = episodes[(episodes["episode"] >= first) & (episodes["episode"] <= last)]
    expected = window.groupby(["variant", "seed"])["steps"].mean().groupby("variant").mean()
    got = results.per_variant.set_index(["variant", "metric"])["mean"]
    for variant in ("attention", "baseline"):
        assert got[variant, "steps_last100"] == pytest.approx(expected[variant])


def test_last_window_is_100_at_paper_scale_and_a_third_of_a_short_run():
    assert table.last_window(300) == (201, 300)
    assert table.last_window(600) == (501, 600)
    assert table.last_window(12) == (9, 12)
    assert table.last_window(2) == (2, 2)


# ---------------------------------------------------------------------------------------------- claims
def _claims_cli(tables, tmp_path, name, extra=()):
    md, csv = tmp_path / f"{name}.md", tmp_path / f"{name}.csv"
    argv = ["claims", *SMOKE, "--episodes", str(tables[0]), "--eval", str(tables[1]), "--claims", str(CLAIMS)]
    assert run_command(claims_cmd, [*argv, "--out-md", str(md), "--out-csv", str(csv), *extra]) == 0
    return md, csv


def test_claims_give_a_verdict_for_every_claim(smoke_runs, tables, tmp_path):
    ids = [c["id"] for c in yaml.safe_load(CLAIMS.read_text())["claims"]]
    md, csv = _claims_cli(tables, tmp_path, "with_runs", ["--runs", *run_dirs(smoke_runs)])
    frame = pd.read_csv(csv)
    assert list(frame.columns) == claims.CSV_COLUMNS
    assert frame["id"].tolist() == ids
    assert set(frame["verdict"]) <= {"supported", "not supported", "inconclusive"}
    compared = frame[frame["n_seeds_baseline"].notna() & frame["n_seeds_attention"].notna()]
    assert set(compared["n_seeds_attention"]) == {2} and set(compared["n_seeds_baseline"]) == {2}
    ok = frame["difference"].notna()
    assert (frame.loc[ok, "ci_low"] <= frame.loc[ok, "difference"] + 1e-9).all()
    assert (frame.loc[ok, "difference"] <= frame.loc[ok, "ci_high"] + 1e-9).all()
    assert frame.loc[ok, "prob_claimed_order"].between(0, 1).all()
    text = md.read_text()
    assert "## Verdict rule" in text and "supported" in text
    table_rows = [line for line in text.splitlines() if line.startswith("| ") and not line.startswith("| id")]
    assert len(table_rows) == len(ids)
    for claim_id, row in zip(ids, table_rows, strict=True):
        assert row.startswith(f"| {claim_id} |") and row.rstrip().endswith("** |")
    # the smoke windows are the paper's thirds of a 12-episode run
    episodes = frame.set_index("id")["episodes"]
    assert episodes["reward_late"] == "5-12" and episodes["reward_early"] == "1-4"
    md2, csv2 = _claims_cli(tables, tmp_path, "again", ["--runs", *run_dirs(smoke_runs)])
    assert csv2.read_bytes().splitlines()[0] == csv.read_bytes().splitlines()[0]
    # every claim is deterministic, the training-compute one included (FLOPs are counted, not timed)
    assert csv2.read_bytes() == csv.read_bytes() and md2.read_bytes() == md.read_bytes()
    compute = frame.set_index("id").loc["compute"]
    assert compute["verdict"] == "supported" and compute["attention"] > compute["baseline"] > 0


def test_claims_without_runs_mark_the_provenance_claim_not_checked(tables, tmp_path):
    _, csv = _claims_cli(tables, tmp_path, "no_runs")
    frame = pd.read_csv(csv).set_index("id")
    assert frame.loc["compute", "verdict"] == "not checked"
    assert (frame.drop(index="compute")["verdict"] != "not checked").all()


def test_window_scaling():
    assert claims_file.scale_window((101, 300), 300, 300) == (101, 300)
    assert claims_file.scale_window((1, 100), 300, 300) == (1, 100)
    assert claims_file.scale_window((1, 100), 300, 12) == (1, 4)
    assert claims_file.scale_window((101, 300), 300, 12) == (5, 12)
    assert claims_file.scale_window((101, 300), 300, 60) == (21, 60)
    assert claims_file.scale_window((1, 100), 300, 1) == (1, 1)


def test_verdict_rule():
    assert claims.verdict(1, 2.0, 1.0, 3.0, 5)[0] == "supported"
    assert claims.verdict(-1, -2.0, -3.0, -1.0, 5)[0] == "supported"
    assert claims.verdict(1, 1.0, -1.0, 3.0, 5)[0] == "inconclusive"
    assert claims.verdict(1, -1.0, -3.0, 1.0, 5)[0] == "not supported"
    label, note = claims.verdict(1, -2.0, -3.0, -1.0, 5)
    assert label == "not supported" and "contradicted" in note
    assert claims.verdict(1, 0.0, 0.0, 0.0, 5)[0] == "not supported"
    assert claims.verdict(1, 2.0, 1.0, 3.0, 1)[0] == "inconclusive"


def test_malformed_claims_file_is_refused(tmp_path):
    data = yaml.safe_load(CLAIMS.read_text())
    data["claims"][0]["direction"] = "attention >= baseline"
    path = tmp_path / "claims.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(claims_file.ClaimsError, match="reward_late.*direction"):
        claims_file.load_claims(path)
    data = yaml.safe_load(CLAIMS.read_text())
    data["claims"][1]["window"] = [0, 400]
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(claims_file.ClaimsError, match="window"):
        claims_file.load_claims(path)


def test_every_claim_has_a_paraphrase_a_section_and_a_direction():
    parsed = claims_file.load_claims(CLAIMS)
    ids = {c.id for c in parsed.claims}
    for needed in ("reward_late", "reward_early", "steps_all", "success_rate", "reward_overall", "coverage"):
        assert needed in ids
    assert {"convergence", "compute"} <= ids
    for claim in parsed.claims:
        assert claim.text and claim.where and claim.how


def test_the_verdict_matrix_refuses_a_table_without_held_out_success():
    from replication.analysis import verdicts
    from replication.errors import RunFileError

    claims = pd.DataFrame(
        {"id": ["c"], "difference": [0.1], "ci_low": [0.0], "ci_high": [0.2], "verdict": ["supported"]}
        | {"measure": ["mean"], "metric": ["return"], "n_seeds_attention": [5], "n_seeds_baseline": [5]}
        | {"prob_claimed_order": [0.8], "prob_ci_low": [0.6], "prob_ci_high": [1.0]}
    )
    no_peers = pd.DataFrame()
    references = pd.DataFrame({"policy": ["scripted", "straight"], "success_rate": [1.0, 0.5]})
    row = {"variant": "attention", "mean": 0.3, "ci_low": 0.2, "ci_high": 0.4, "n_seeds": 5}
    table = pd.DataFrame([row | {"metric": "heldout_success_rate"}, row | {"variant": "baseline", "mean": 0.1}])
    table.loc[1, "metric"] = "heldout_success_rate"
    long = verdicts.matrix({"r": (claims, table, references, no_peers)})
    assert long["verdict"].iloc[0] == "attention=0.3 [0.2, 0.4] baseline=0.1 [0.2, 0.4]; scripted=1 straight=0.5"
    assert long["effect"].iloc[0] == pytest.approx(0.2)
    with pytest.raises(RunFileError, match="regime r: its table1_results.csv has no heldout_success_rate rows"):
        verdicts.matrix({"r": (claims, table.assign(metric="final_eval_success_rate"), references, no_peers)})


def test_a_verdict_held_only_where_every_replicate_gives_the_same_one():
    from replication.analysis import forest, verdicts

    def claims_with(*words):
        return pd.DataFrame(
            {"id": ["a", "b"], "difference": [0.1, 0.2], "ci_low": [0.0, 0.1], "ci_high": [0.2, 0.3]}
            | {"verdict": list(words), "n_seeds_attention": [5, 5], "n_seeds_baseline": [5, 5]}
            | {"measure": ["mean", "mean"], "metric": ["return", "success"]}
            | {"prob_claimed_order": [0.8, 0.9], "prob_ci_low": [0.6, 0.7], "prob_ci_high": [1.0, 1.0]}
        )

    references = pd.DataFrame({"policy": ["scripted", "straight"], "success_rate": [1.0, 0.5]})
    row = {"metric": "heldout_success_rate", "mean": 0.3, "ci_low": 0.2, "ci_high": 0.4, "n_seeds": 5}
    table = pd.DataFrame([row | {"variant": "attention"}, row | {"variant": "baseline"}])
    regime = (claims_with("supported", "inconclusive"), table, references, pd.DataFrame())
    long = verdicts.matrix({"r": regime, "s": regime})
    assert verdicts.with_replicates(long, {}) is long, "without replicates verdicts.csv keeps its columns"
    replicated = verdicts.with_replicates(
        long, {"r": [claims_with("supported", "inconclusive"), claims_with("supported", "not supported")]}
    )
    r = replicated[replicated["regime"] == "r"].set_index("claim")
    assert r.loc["a", "held"] == "yes" and r.loc["b", "held"] == "no"
    assert r.loc["b", "replicate_verdicts"] == "inconclusive; not supported"
    assert (replicated[replicated["regime"] == "s"]["held"] == "").all()
    assert verdicts.held_counts(replicated) == (1, 1)
    markdown = verdicts.to_markdown(replicated)
    assert "**1 held** in every replicate and **1 moved**" in markdown
    assert "+20.0 pp [+10.0, +30.0] **inconclusive** (n=5; moved: not supported in 1 of 2)" in markdown
    assert "+0.100 [0.000, +0.200] **supported** (n=5; held 2/2)" in markdown
    assert "attention=30.0% [20.0, 40.0]" in markdown, "the success row in percentages"
    assert "| b | inconclusive* | inconclusive |" in verdicts.to_compact_markdown(replicated)
    forest.render(replicated)  # draws the moved mark without a row count mismatch


def test_the_forest_plot_s_legend_stays_inside_the_figure_and_clear_of_its_title_for_every_committed_regime():
    from replication.analysis import forest, verdicts

    long = verdicts.read(ROOT / "figures" / "verdicts.csv")
    first = long[long["regime"] == long["regime"].iloc[0]]
    names = list(dict.fromkeys(long["regime"]))  # config.yaml's regimes, nine of them now
    assert len(names) >= 9
    assert len(forest.REGIME_STYLES) >= len(names), "two regimes would share a marker and a colour: add a style"
    for count in sorted({3, 4, 6, len(names)}):
        fig = forest.render(pd.concat([first.assign(regime=name) for name in names[:count]], ignore_index=True))
        renderer = fig.canvas.get_renderer()
        legend = fig.axes[0].get_legend().get_window_extent(renderer)
        title = fig._suptitle.get_window_extent(renderer)
        assert legend.x0 >= 0 and legend.x1 <= fig.bbox.width, f"{count} regimes: the legend leaves the figure"
        assert legend.y1 <= title.y0, f"{count} regimes: the legend runs into the title"
