"""docs/tutorial.md runs as written: every ``bash`` and ``python`` block, in order.

Oracle: the tutorial's own statements. Its blocks run in an empty temporary folder (not the
checkout: the shipped data files come from ``railride data``) with this environment's
``railride`` and ``python`` first on the PATH; a block that fails, or an ``assert`` in a
Python block (the tutorial states its numbers as asserts), fails the test and names the
block. ``console`` blocks (the install commands, which CI itself runs) and ``text`` blocks
are not run; any other fence language fails, so that a typo cannot hide a block.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

#: Subprocess timeout: a guard against a hang only, never a time limit (the slowest run here
#: takes about a minute on a quiet machine and several under load; an hour is >= 10x that).
HANG_GUARD_S = 3600

TUTORIAL = Path(__file__).resolve().parents[1] / "docs" / "tutorial.md"
RUN = ("bash", "python")
SHOWN = ("console", "text")
_FENCE = re.compile(r"^```(?P<lang>[\w+-]*)[^\n]*\n(?P<code>.*?)^```\s*$", re.MULTILINE | re.DOTALL)


def blocks(text: str) -> list[tuple[int, str, str]]:
    """``(line, language, code)`` of every fenced block."""
    return [
        (text[: m.start()].count("\n") + 1, m["lang"], m["code"]) for m in _FENCE.finditer(text)
    ]


def test_the_tutorial_has_runnable_blocks_in_known_languages():
    found = blocks(TUTORIAL.read_text(encoding="utf-8"))
    langs = {lang for _, lang, _ in found}
    assert langs <= set(RUN + SHOWN), f"unknown fence languages {langs - set(RUN + SHOWN)}"
    assert sum(lang == "bash" for _, lang, _ in found) >= 5
    assert sum(lang == "python" for _, lang, _ in found) >= 5


def test_every_block_of_the_tutorial_runs(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    env["MPLBACKEND"] = "Agg"
    ran = 0
    for line, lang, code in blocks(TUTORIAL.read_text(encoding="utf-8")):
        if lang not in RUN:
            continue
        if lang == "bash":
            cmd = ["bash", "-euo", "pipefail", "-c", code]
        else:
            script = tmp_path / f"block_{line}.py"
            script.write_text(code, encoding="utf-8")
            cmd = [sys.executable, str(script)]
        done = subprocess.run(
            cmd,
            cwd=tmp_path,
            env=env,
            capture_output=True,
            text=True,
            timeout=HANG_GUARD_S,
            check=False,
        )
        if done.returncode != 0:
            pytest.fail(
                f"docs/tutorial.md line {line} ({lang}) failed:\n{code}\n"
                f"stdout:\n{done.stdout}\nstderr:\n{done.stderr}"
            )
        ran += 1
    assert ran >= 10
    for made in ("comfort.png", "chart.png", "sweep_stiffer.csv", "lighter.yaml"):
        assert (tmp_path / made).is_file(), made
