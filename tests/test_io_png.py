"""railride.io.save_figure's own PNG encoder (Agg canvases) against matplotlib's PNG.

Oracle: ``savefig(format="png")`` (Pillow's encoder), decoded by Pillow; the two files must
hold the same pixels and the same dpi. Exact equality: both encoders are lossless.
"""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image

from railride.io import save_figure


def _figure(agg: bool, transparent: bool) -> Figure:
    fig = Figure(figsize=(3.1, 2.3), dpi=100)
    if agg:
        FigureCanvasAgg(fig)
    if transparent:
        fig.patch.set_alpha(0.0)
    ax = fig.subplots()
    f = np.geomspace(0.5, 40.0, 200)
    ax.loglog(f, 1.0 / (1.0 + f**2), label="a curve")
    ax.fill_between(f, 1e-4, 1.0 / (1.0 + f**2), alpha=0.3)
    ax.set_title("$\\Phi(f)$, a title")
    ax.legend()
    return fig


def _pixels(path):
    with Image.open(path) as im:
        return np.asarray(im.convert("RGBA")), im.mode, im.info.get("dpi")


@pytest.mark.parametrize("bbox", ["standard", "tight"])
@pytest.mark.parametrize("transparent", [False, True])
@pytest.mark.parametrize("agg", [True, False])
def test_png_has_matplotlibs_pixels_and_dpi(tmp_path, agg, transparent, bbox):
    fig = _figure(agg, transparent)
    with matplotlib.rc_context({"savefig.dpi": 150, "savefig.bbox": bbox}):
        save_figure(fig, [tmp_path / "ours.png"])
        fig.savefig(tmp_path / "theirs.png", format="png")
    ours, mode, dpi = _pixels(tmp_path / "ours.png")
    theirs, _, their_dpi = _pixels(tmp_path / "theirs.png")
    assert ours.shape == theirs.shape
    if bbox == "standard":
        assert ours.shape == (345, 465, 4)  # 3.1 x 2.3 in at 150 dpi
    assert np.array_equal(ours, theirs)
    assert dpi == pytest.approx(their_dpi, abs=1e-3)
    # opaque images without their alpha channel, transparent ones with it
    assert mode == ("RGBA" if transparent or not agg else "RGB")
    if transparent:
        assert ours[..., 3].min() == 0


def test_png_is_a_valid_file_with_crcs(tmp_path):
    fig = _figure(True, False)
    save_figure(fig, [tmp_path / "f.png"])
    with Image.open(tmp_path / "f.png") as im:
        im.verify()  # chunk CRCs and structure
