"""Digital weighting filters (railride.weighting_filters) against the analogue weightings.

Oracle: the standard's analogue transfer functions (railride.comfort.weighting, ISO 8041-1
Formulae 1-5). Tolerances: the module's table of measured errors, plus half a unit of its last
printed digit. Two routes to the digital response: the filter's frequency response
(scipy.signal.sosfreqz, in response_error) and, independently, a sine run through
railride.comfort.weight_signal (scipy.signal.sosfilt) to its steady state.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from railride import comfort
from railride import weighting_filters as wf

CASES = [
    ("Wb", "iso8041"),
    ("Wb", "en12299"),
    ("Wd", None),
    ("Wk", None),
    ("Wc", None),
    ("Wp", None),
]
#: The module docstring's table: (max |magnitude error| to fs/4, max |phase error| in deg to
#: fs/4, max |magnitude error| fs/4 .. 0.45 fs), each with half a unit of its last digit.
TABLE = {
    "min-100": (0.01425, 0.4805, 0.7415),
    "200": (0.005775, 0.1095, 0.4355),
    "256": (0.003595, 0.07005, 0.1775),
    "400-20000": (0.001335, 0.06065, 0.4515),
}


def _group(fs: float) -> str:
    return "min-100" if fs <= 100 else "200" if fs == 200 else "256" if fs == 256 else "400-20000"


@pytest.mark.parametrize("name,variant", CASES)
def test_response_within_the_documented_error(name, variant):
    low = wf.min_sample_rate(name, variant)
    for fs in sorted({low, 100.0, 200.0, 256.0, 400.0, 1000.0, 5000.0, 20000.0}):
        mag_max, phase_max, above_max = TABLE[_group(fs)]
        mag, phase = wf.response_error(name, fs, np.geomspace(0.05, fs / 4, 3000), variant)
        assert np.max(np.abs(mag)) <= mag_max, (name, fs)
        assert np.max(np.abs(phase)) <= phase_max, (name, fs)
        above, _ = wf.response_error(name, fs, np.linspace(fs / 4, 0.45 * fs, 500), variant)
        assert np.max(np.abs(above)) <= above_max, (name, fs)


@pytest.mark.parametrize("name,variant", [("Wb", "en12299"), ("Wd", None)])
@pytest.mark.parametrize("f_hz", [10.0, 20.0, 40.0, 50.0])
def test_sine_through_the_filter_has_the_analogue_gain(name, variant, f_hz):
    """At fs = 200 Hz (the rate where the bilinear design was -9.9 % / -12 % at 40 Hz): a sine
    through weight_signal, after 30 s (the slowest pole, 0.4 Hz, has decayed by 1e-20), has the
    analogue |W(f)| to the table's 0.58 % and its phase to 0.11 deg; and the digital filter's
    own response to 1e-9 (the projection onto whole periods is exact)."""
    fs = 200.0
    t = np.arange(round(40.0 * fs)) / fs
    y = comfort.weight_signal(name, np.sin(2 * math.pi * f_hz * t), fs, variant)
    tail = t >= 30.0  # 10 s: a whole number of periods at every f above
    c = 2 * np.mean(y[tail] * np.exp(-2j * math.pi * f_hz * t[tail]))
    got = 1j * c  # sin(wt) = Im(e^{jwt}): the output's complex gain
    want = complex(comfort.weighting(name, f_hz, variant))
    mag_max, phase_max, _ = TABLE["200"]
    assert abs(abs(got) / abs(want) - 1) <= mag_max
    assert abs(math.degrees(np.angle(got / want))) <= phase_max
    mag, phase = wf.response_error(name, fs, [f_hz], variant)
    assert abs(got) / abs(want) - 1 == pytest.approx(mag[0], abs=1e-9)
    assert math.degrees(np.angle(got / want)) == pytest.approx(phase[0], abs=1e-6)


def test_sample_rate_too_low_is_refused():
    """Every corner but the 100 Hz band limit at or below fs/4: Wb needs 64 Hz."""
    assert wf.min_sample_rate("Wb", "en12299") == pytest.approx(64.0)
    with pytest.raises(ValueError, match=r"fs_hz=50.0 too low for Wb.*fs_hz >= 64 Hz"):
        wf.design_sos("Wb", 50.0, "en12299")
