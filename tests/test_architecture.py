"""The package's shape: short functions, imports that point one way, one registry of variants."""

import ast
import json
from pathlib import Path

from replication import config, variants

PACKAGE = Path(__file__).resolve().parent.parent / "replication"
MAX_LINES = 60


def _functions(tree: ast.AST):
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            yield node


def test_no_function_is_longer_than_60_lines():
    long = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for fn in _functions(ast.parse(path.read_text())):
            start = min([fn.lineno, *(d.lineno for d in fn.decorator_list)])
            length = fn.end_lineno - start + 1
            if length > MAX_LINES:
                long.append(f"{path.relative_to(PACKAGE.parent)}:{fn.lineno} {fn.name} ({length} lines)")
    assert not long, "functions over 60 lines:\n" + "\n".join(long)


def test_the_schema_lists_exactly_the_registered_variants():
    enum = config.schema()["properties"]["variants"]["items"]["enum"]
    assert enum == list(variants.VARIANTS)


def test_every_registered_critic_resolves_to_a_class():
    for variant in variants.VARIANTS.values():
        assert isinstance(variant.critic_class(), type), variant.name
        assert variant.description
    assert set(variants.COMPARED) <= set(variants.VARIANTS)


def test_the_claims_schema_lists_the_measures_tables_and_directions_the_code_knows():
    from replication.analysis import claims_file

    claim = config.schema(claims_file.CLAIMS_SCHEMA)["$defs"]["claim"]["properties"]
    assert claim["measure"]["enum"] == list(claims_file.MEASURES)
    assert claim["table"]["enum"] == list(claims_file.TABLES)
    assert claim["direction"]["enum"] == [*claims_file.COMPARISONS, *claims_file.TRENDS]


def test_the_schemas_ship_with_the_package():
    for name in ("config.schema.json", "claims.schema.json", "spec.schema.json"):
        assert config.schema_path(name).is_file()
        json.loads(config.schema_path(name).read_text())


# Which subpackages each layer may import (besides the top-level modules: config, errors, contracts, variants,
# outputs). commands/ and cli may import anything.
ALLOWED = {
    "world": set(),
    "learn": {"world"},
    "analysis": set(),  # reads run files only: no learn, so no torch
    "episodes": {"world", "learn"},
    "checks": {"world", "learn", "analysis"},  # the critic bench measures its fits with analysis's pure functions
    "peers": {"world", "learn", "episodes"},
}
LAYERS = {"world", "learn", "analysis", "episodes", "checks", "peers", "commands"}


def _imported_layers(path: Path) -> set[str]:
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
        if isinstance(node, ast.ImportFrom) and node.module:
            names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        for name in names:
            parts = name.split(".")
            if parts[0] == "replication" and len(parts) > 1 and parts[1] in LAYERS:
                found.add(parts[1])
    return found


def test_imports_point_one_way():
    wrong = []
    for layer, allowed in ALLOWED.items():
        for path in sorted((PACKAGE / layer).glob("*.py")):
            bad = _imported_layers(path) - allowed - {layer}
            if bad:
                wrong.append(f"{path.relative_to(PACKAGE.parent)} imports {', '.join(sorted(bad))}")
    for path in sorted(PACKAGE.glob("*.py")):  # the base: config, errors, contracts, variants, outputs
        if path.name not in ("cli.py", "__main__.py") and _imported_layers(path):
            wrong.append(f"{path.relative_to(PACKAGE.parent)} imports {', '.join(sorted(_imported_layers(path)))}")
    assert not wrong, "\n".join(wrong)
