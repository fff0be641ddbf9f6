"""The import direction between the engine and the replication is one way.

Oracle: the source itself. Every module of ``src/railride`` outside ``replication/`` is parsed
and its imports (``import x``, ``from x import y``, relative ones resolved against the
module's package) are collected; none may name ``railride.replication``. A second test runs a
fresh interpreter that imports every engine module and checks ``sys.modules``, which catches an
import hidden in a string (``importlib.import_module``) that the parse cannot see. Last, the
house rule on module size (no module of ``src/railride`` over about 1,000 lines), counted.
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src"
PACKAGE = SRC / "railride"
REPLICATION = PACKAGE / "replication"


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def engine_modules() -> list[Path]:
    """Every ``.py`` file of the package that is not in the replication subpackage."""
    return sorted(p for p in PACKAGE.rglob("*.py") if REPLICATION not in p.parents)


def imported_names(path: Path, module: str | None = None) -> set[str]:
    """The absolute module names a file imports (relative imports resolved against ``module``,
    by default the file's own dotted name under ``src``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    module = module or _module_name(path)
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            names.add(target)
            # ``from railride import replication`` names the subpackage as an attribute
            names.update(f"{target}.{alias.name}" for alias in node.names)
    return names


def test_the_parse_sees_relative_and_absolute_imports(tmp_path):
    # the oracle's own check: a planted import of each form is found
    planted = tmp_path / "planted.py"
    text = "from ..replication import claims\nimport railride.replication.scan\nfrom railride import replication\n"
    planted.write_text(text, encoding="utf-8")
    names = imported_names(planted, module="railride.explore.planted")
    assert "railride.replication.claims" in names
    assert "railride.replication.scan" in names
    assert "railride.replication" in names


def test_there_are_engine_modules_to_check():
    names = {_module_name(p) for p in engine_modules()}
    # the concepts the engine must hold; a rename that empties the walk would pass vacuously
    for needed in (
        "railride.model",
        "railride.frf",
        "railride.ride",
        "railride.cli",
        "railride.plots",
    ):
        assert needed in names
    assert not any(n.startswith("railride.replication") for n in names)


@pytest.mark.parametrize("path", engine_modules(), ids=lambda p: str(p.relative_to(SRC)))
def test_no_engine_module_imports_the_replication(path):
    bad = sorted(
        n
        for n in imported_names(path)
        if n == "railride.replication" or n.startswith("railride.replication.")
    )
    assert not bad, (
        f"{path.relative_to(SRC)} imports {bad}: the engine must not depend on the replication"
    )


def test_importing_the_engine_loads_no_replication_module():
    modules = sorted(_module_name(p) for p in engine_modules() if p.name != "__main__.py")
    code = (
        "import importlib, json, sys\n"
        f"for name in {modules!r}:\n"
        "    importlib.import_module(name)\n"
        "print(json.dumps(sorted(m for m in sys.modules if m.startswith('railride.replication'))))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []


#: The house rule's "no module over about 1,000 lines": 1,000 with the 5 % that "about" allows
#: (a module past it is split by concept, as cli.py into _cli_options.py and cli_measured.py).
MAX_MODULE_LINES = 1050


def test_no_module_is_over_about_a_thousand_lines():
    sizes = {
        str(p.relative_to(SRC)): len(p.read_text(encoding="utf-8").splitlines())
        for p in PACKAGE.rglob("*.py")
    }
    assert len(sizes) > 20
    too_long = {k: n for k, n in sizes.items() if n > MAX_MODULE_LINES}
    assert not too_long, f"modules over {MAX_MODULE_LINES} lines: {too_long}"
