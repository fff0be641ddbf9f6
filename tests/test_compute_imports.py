"""workflow/scripts/_compute.import_scipy_signal: scipy.signal imported without the array-API
notes scipy writes into its docstrings, and scipy left as it was found.

Oracle: scipy's own ``lfilter`` docstring text and parser class, read in the same fresh process
(a subprocess: the import happens once per process).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CHECK = """
import sys
sys.path.insert(0, sys.argv[1])
import scipy._lib._array_api as xa
parser = xa.FunctionDoc
from _compute import import_scipy_signal
import_scipy_signal()
import scipy.signal
assert xa.FunctionDoc is parser, "the docstring parser was not put back"
doc = scipy.signal.lfilter.__doc__
assert doc.lstrip().startswith("Filter data along one-dimension"), doc[:80]
assert "Array API Standard Support" not in doc
y = scipy.signal.lfilter([1.0], [1.0, -0.5], [1.0, 0.0, 0.0])
assert list(y) == [1.0, 0.5, 0.25], y  # y[n] = x[n] + 0.5 y[n-1], exact in binary
print("ok")
"""


def test_scipy_signal_imported_without_docstring_notes():
    out = subprocess.run(
        [sys.executable, "-c", CHECK, str(ROOT / "workflow" / "scripts")],
        check=False,
        capture_output=True,
        text=True,
        timeout=600,  # hang guard only
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"
