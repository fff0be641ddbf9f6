"""Packaging: declared dependencies, shipped data files, the optional explorer extra.

Oracles: the package's own imports (every third-party module a file under src/railride/
imports, read from its syntax tree, is a declared dependency or in an extra), the pins of
environment.txt (each satisfies pyproject's bound: the tested versions are allowed ones), the
files in git (every data file is under src/railride/data and data/ is a link to it), and the
error a missing extra must give.
"""

from __future__ import annotations

import ast
import builtins
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement

from railride import cli
from railride.datafiles import DEFAULT_VEHICLE, data_dir, data_path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "railride"
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
#: Import name -> distribution name, where they differ.
DISTRIBUTION = {"yaml": "pyyaml"}


def _requirements(extra: str | None = None) -> dict[str, Requirement]:
    reqs = PYPROJECT["optional-dependencies"][extra] if extra else PYPROJECT["dependencies"]
    return {Requirement(r).name.lower(): Requirement(r) for r in reqs}


def _imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names - set(sys.stdlib_module_names) - {"railride", "__future__"}


def test_every_imported_package_is_a_declared_dependency():
    core = set(_requirements())
    explore = set(_requirements("explore"))
    for path in sorted(SRC.rglob("*.py")):
        allowed = core | (explore if "explore" in path.relative_to(SRC).parts else set())
        for module in _imported_modules(path):
            assert DISTRIBUTION.get(module, module) in allowed, (
                f"{path.relative_to(ROOT)} imports {module}, which pyproject.toml does not "
                "declare (dependencies, or the explore extra for railride/explore/)"
            )


def test_environment_pins_satisfy_the_declared_bounds():
    pins = {}
    for line in (ROOT / "environment.txt").read_text().splitlines():
        line = line.split("#")[0].strip()
        if "==" in line:
            name, version = line.split("==")
            pins[name.strip().lower()] = version.strip()
    for req in [*_requirements().values(), *_requirements("explore").values()]:
        assert req.name.lower() in pins, f"{req.name}: declared but not pinned in environment.txt"
        assert req.specifier.contains(pins[req.name.lower()]), (
            f"{req.name}=={pins[req.name.lower()]} (environment.txt) outside {req}"
        )


def test_data_files_live_once_in_the_package():
    # data/ in the checkout is a link to the package's folder (git stores the link), so the
    # workflow's data/... paths and the wheel's files are the same files.
    assert (ROOT / "data").is_symlink()
    assert (ROOT / "data").resolve() == data_dir().resolve() == (SRC / "data").resolve()
    tracked = subprocess.run(
        ["git", "ls-files", "-s", "data"], cwd=ROOT, capture_output=True, text=True, check=False
    ).stdout.split()
    if tracked:  # a git checkout: mode 120000 is a symbolic link
        assert tracked[0] == "120000"
    assert data_path(DEFAULT_VEHICLE).is_file()


@pytest.mark.parametrize(
    "relative,error,words",
    [
        ("vehicles/no_such_car.csv", FileNotFoundError, "vehicles/ holds fe_car.csv"),
        ("nowhere/x.csv", FileNotFoundError, "./ holds"),
        ("../pyproject.toml", ValueError, "without '..'"),
        ("/etc/passwd", ValueError, "relative"),
    ],
)
def test_data_path_names_what_is_shipped(relative, error, words):
    with pytest.raises(error, match=f"relative = '{relative}'") as info:
        data_path(relative)
    assert words in str(info.value)


def test_explorer_without_its_extra_says_how_to_install_it(monkeypatch, capsys):
    real_import = builtins.__import__

    def no_bokeh(name, *args, **kwargs):
        if name.split(".")[0] == "bokeh":
            raise ImportError(f"No module named {name!r}")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_bokeh)
    from railride import explore

    with pytest.raises(ImportError, match=r"pip install 'railride\[explore\]'"):
        explore.serve()
    assert cli.main(["explore", "--port", "5999"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("railride explore: error: the explorer needs") and "\n" not in err[:-1]


def test_no_committed_file_names_a_path_outside_the_repository():
    # Oracle: the project stands alone (a path to a folder outside it exists on no user's
    # machine). The patterns are assembled so that this file does not match itself.
    # A home-relative path (a tilde, a name, a slash) is looked for in binary files too, read
    # as UTF-8 with the undecodable bytes dropped: a PNG's compressed stream once held one.
    patterns = ["/" + "work/", "shared" + "/"]
    home = re.compile("~" + r"[\w.-]*/")
    listed = subprocess.run(
        ["git", "ls-files", "src", "docs", "workflow", "README.md", "tests"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    ).stdout.split()
    if not listed:
        pytest.skip("not a git checkout")
    found = []
    for name in listed:
        path = ROOT / name
        if path.is_symlink() or not path.is_file():
            continue
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:  # a binary file (docs/explorer.png)
            hits = home.findall(path.read_bytes().decode("utf-8", errors="ignore"))
            found += [f"{name} (binary): {h!r}" for h in hits]
            continue
        for number, line in enumerate(text.splitlines(), start=1):
            if any(p in line for p in patterns) or home.search(line):
                found.append(f"{name}:{number}: {line.strip()[:80]}")
    assert not found, "\n".join(found)


def test_version_has_a_dated_changelog_section_and_the_citation_agrees(capsys):
    # Oracle: the version is defined once (railride.__version__); the CHANGELOG's section for it
    # carries an ISO date and CITATION.cff names the same version.
    import re

    from railride import __version__
    from railride.cli import main

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"railride {__version__}"
    changelog = (ROOT / "CHANGELOG.md").read_text()
    assert re.search(
        rf"^## {re.escape(__version__)} - \d{{4}}-\d{{2}}-\d{{2}}$", changelog, re.MULTILINE
    )
    assert f"\nversion: {__version__}\n" in (ROOT / "CITATION.cff").read_text()
