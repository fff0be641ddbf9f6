"""The claims' frequency windows: as the claims table states them, and each around its own
mode only.

The class of bug: a measure's window is a number in code that no claim test sees (the torsion
window widened from +-0.8 to +-2 Hz passed every test, because the ratios it feeds stay above
their bounds). Oracles: the claims table's own wording of each window (``+- 0.8 Hz``; the
table is what the verdicts are read against), and the modes' damped frequencies of the
paper's car (railride.frf.modes): a window must hold its own mode and none of the others.
"""

import re

import pytest

from railride.frf import modes
from railride.model import build_model
from railride.replication import measures as M
from railride.replication.claims import load_claims
from railride.replication.context import mode_frequency

MODES = ("1st bending", "1st torsion", "2nd bending")
WINDOWS = {"1st bending": M._b1_window, "1st torsion": M._torsion_window, "2nd bending": M._b2_window}  # fmt: skip


class _Ctx:
    """What the window functions read: the vehicle and the modes' damped frequencies."""

    def __init__(self, vehicle):
        self.vehicle = vehicle
        self._modes = modes(build_model(vehicle))

    def mode_hz(self, name):
        return mode_frequency(self._modes, name)


@pytest.fixture(scope="module")
def ctx(vehicle):
    return _Ctx(vehicle)


def _stated_half_widths() -> dict[str, set[float]]:
    text = " ".join(load_claims()["quantity"])
    stated = {
        "1st bending": re.findall(r"1st bending \(\+- ([0-9.]+) Hz\)", text),
        "1st torsion": re.findall(r"torsion \(?\+- ([0-9.]+) Hz", text),
        "2nd bending": re.findall(r"(?:15\.12|the 2nd) \(?\+- ([0-9.]+) Hz", text),
    }
    return {k: {float(x) for x in v} for k, v in stated.items()}


@pytest.mark.parametrize("mode", MODES)
def test_window_is_the_stated_one_and_holds_only_its_mode(ctx, mode):
    lo, hi = WINDOWS[mode](ctx)
    stated = _stated_half_widths()[mode]
    assert len(stated) == 1, stated  # the table states one width per mode
    assert (hi - lo) / 2 == pytest.approx(stated.pop(), abs=1e-12)
    centre = (lo + hi) / 2
    own = mode_frequency(ctx._modes, mode) if mode != "2nd bending" else centre
    assert lo < own < hi
    for other in MODES:
        if other != mode:
            f = mode_frequency(ctx._modes, other)
            assert not lo <= f <= hi, (mode, (lo, hi), other, f)
