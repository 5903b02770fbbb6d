"""derive_seed: streams of different purposes or words differ, and the one known overlap stays where it is."""

import ast
from pathlib import Path

from conftest import ROOT

from replication.learn.seeding import derive_seed


def test_purposes_and_words_give_different_seeds():
    seeds = {derive_seed(s, p, *w) for s in (0, 1) for p in ("env", "torch") for w in ((), (1,), (2,), (1, 1))}
    assert len(seeds) == 16


def test_a_trailing_zero_word_gives_the_same_seed():
    """numpy's SeedSequence ignores trailing zero words: derive_seed(s, p) is derive_seed(s, p, 0)."""
    assert derive_seed(7, "demo") == derive_seed(7, "demo", 0) == derive_seed(7, "demo", 0, 0)


def _purposes_used_both_ways() -> set[str]:
    """Purposes (string constants or literals) passed to derive_seed both with and without extra words."""
    bare, extended = set(), set()
    for path in sorted((ROOT / "replication").rglob("*.py")):
        tree = ast.parse(Path(path).read_text())
        constants = {
            t.id: n.value.value
            for n in ast.walk(tree)
            if isinstance(n, ast.Assign) and isinstance(n.value, ast.Constant) and isinstance(n.value.value, str)
            for t in n.targets
            if isinstance(t, ast.Name)
        }
        for call in ast.walk(tree):
            if isinstance(call, ast.Call) and getattr(call.func, "id", None) == "derive_seed" and len(call.args) >= 2:
                purpose = call.args[1]
                name = purpose.value if isinstance(purpose, ast.Constant) else constants.get(getattr(purpose, "id", ""))
                (bare if len(call.args) == 2 else extended).add(name)
    return bare & extended


def test_only_the_two_documented_purposes_share_a_stream():
    assert _purposes_used_both_ways() == {"demonstrations", "reference"}
