"""The tables' number formats: one per kind of quantity, no scientific notation, an estimate and its CI bounds at
one precision."""

import re

import numpy as np
import pytest

from replication.analysis import formats

SCIENTIFIC = re.compile(r"\d[eE][+-]?\d")


@pytest.mark.parametrize("x", [1.731e4, 2.523e4, 5593.0, 97.16983543, 0.0007578, -0.009023, 3.3e-6, 1.5e9])
def test_no_format_prints_scientific_notation(x):
    printed = [
        formats.format_number(x),
        formats.format_count(x),
        formats.format_rate(x),
        formats.format_number_ci(x, x / 2, 2 * x, signed=True),
        formats.format_points_ci(x, x / 2, 2 * x),
    ]
    assert not any(SCIENTIFIC.search(p) for p in printed), printed


def test_each_kind_of_quantity_has_its_format():
    assert formats.format_rate(0.159) == "15.9%"
    assert formats.format_rate_ci(0.159, 0.1463, 0.1707) == "15.9% [14.6, 17.1]"
    assert formats.format_points_ci(-0.006829, -0.01854, 0.004902) == "-0.7 pp [-1.9, +0.5]"
    assert formats.format_count(17310.4) == "17,310" and formats.format_count(10459) == "10,459"
    assert formats.format_share_ci(0.7, 0.2995, 1.0) == "0.70 [0.30, 1.00]"
    assert formats.format_number(8.29865) == "8.30" and formats.format_number(27.07) == "27.1"
    assert formats.format_number(25230.4) == "25,230"


def test_an_estimate_and_its_bounds_share_one_precision():
    assert formats.format_number_ci(8.29865, 6.46994, 9.91063) == "8.30 [6.47, 9.91]"
    assert formats.format_number_ci(0.0748, 0.05366, 0.09268) == "0.0748 [0.0537, 0.0927]"
    assert formats.format_number_ci(0.003373, -0.002374, 0.009087, signed=True) == "+0.00337 [-0.00237, +0.00909]"
    assert formats.format_number_ci(15649.0, 13480.5, 17692.0, signed=True) == "+15,649 [+13,480, +17,692]"
    assert formats.format_number_ci(-0.0946, -4.5618, 4.3727, signed=True) == "-0.09 [-4.56, +4.37]"
    assert formats.format_number_ci(0.0, -1.5, 2.25) == "0.00 [-1.50, 2.25]"


def test_no_negative_zero_and_a_dash_for_missing():
    assert formats.format_number(-0.0001, decimals=2) == "0.00"
    assert formats.format_points(-0.00001) == "0.0 pp"
    assert formats.format_rate(np.nan) == formats.DASH == formats.format_number_ci(np.nan, 0.0, 1.0)


def test_rate_metrics_are_recognised_by_their_column():
    assert all(map(formats.is_rate, ["success", "eval.success_rate", "collision", "coverage", "timeout_rate"]))
    assert not any(map(formats.is_rate, ["return", "steps", "train_gflop"]))


def test_the_tables_the_smoke_dag_writes_have_no_scientific_notation_and_rates_in_percent(smoke_dag):
    tables = sorted((smoke_dag / "results" / "smoke").rglob("*.md"))
    assert {"table1_results.md", "claims.md"} <= {p.name for p in tables}
    for path in tables:
        text = path.read_text()
        assert not SCIENTIFIC.search(text), f"{path.name}: {SCIENTIFIC.search(text).group()}"
    table1 = next(p for p in tables if p.name == "table1_results.md").read_text()
    assert re.search(r"\| success_rate_last100 \| [^|]+ \| \d+\.\d% \[\d+\.\d, \d+\.\d\] \|", table1)
