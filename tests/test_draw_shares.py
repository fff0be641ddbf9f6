"""The drawing shortcuts of workflow/scripts/_draw.py change no pixel and no PDF byte.

Oracle: matplotlib itself without them. The same figures (log axes with mathtext tick labels
and minor ticks, shared and twin axes, a legend, rotated and multi-line texts, a constrained
layout, the figure grown below its frozen layout as ``_common.mark_reading`` does, and a second
save after the view limits changed) are drawn in two fresh processes, once with
``_draw.freeze_layout`` (text measures, layouts, glyph layouts, mathtext parses and ticks
shared) and once with the layout engine run and removed by hand; the PNGs must have equal
pixels and the PDFs equal bytes. The shortcuts patch matplotlib process-wide, hence the subprocesses.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]

SCRIPT = textwrap.dedent(
    """
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(sys.argv[1]) / "workflow" / "scripts"))
    import matplotlib
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from railride.io import save_figure

    shared = sys.argv[3] == "shared"
    if shared:
        from _draw import freeze_layout
    else:
        def freeze_layout(fig):
            fig.get_layout_engine().execute(fig)
            fig.set_layout_engine(None)

    out = Path(sys.argv[2])
    f = np.geomspace(0.5, 40.0, 300)
    with matplotlib.rc_context(fname=str(Path(sys.argv[1]) / "workflow" / "matplotlibrc")):
        for n in range(2):  # the second figure reuses the first one's texts
            fig = Figure(layout="constrained")
            FigureCanvasAgg(fig)
            fig.set_dpi(matplotlib.rcParams["savefig.dpi"])
            axs = fig.subplots(1, 2, sharey=True)
            for k, ax in enumerate(axs):
                ax.loglog(f, 1e-3 / (1 + (f / (3 + k + n)) ** 4), label=f"point {k}")
                ax.set_xlabel("frequency (Hz)")
                ax.set_title(f"panel {k}\\nsecond line")
            axs[0].set_ylabel("PSD ($(m/s^2)^2$/Hz)")
            axs[0].legend()
            axs[0].text(1, 1e-6, "rotated", rotation=30)
            twin = axs[1].twinx()
            twin.plot(f, np.sin(f) + n)
            twin.set_ylabel("coherence")
            fig.suptitle(f"figure {n}")
            freeze_layout(fig)
            w, h = fig.get_size_inches()  # grow below the frozen layout (mark_reading)
            for ax in fig.axes:
                p = ax.get_position()
                ax.set_position([p.x0, (p.y0 * h + 0.16) / (h + 0.16), p.width,
                                 p.height * h / (h + 0.16)])
            fig.set_size_inches(w, h + 0.16)
            fig.text(0.99, 0.01, "at reading: x", ha="right", fontsize=6)
            save_figure(fig, [out / f"f{n}.png", out / f"f{n}.pdf"])
            axs[0].set_xlim(2, 20)  # new view limits: new ticks
            twin.set_ylim(-3, 3)
            save_figure(fig, [out / f"f{n}b.png", out / f"f{n}b.pdf"])
    """
)


def _draw(tmp_path: Path, mode: str) -> Path:
    out = tmp_path / mode
    out.mkdir()
    script = tmp_path / "draw.py"
    script.write_text(SCRIPT, encoding="utf-8")
    subprocess.run(
        [sys.executable, str(script), str(ROOT), str(out), mode],
        check=True,
        cwd=tmp_path,
        timeout=600,  # hang guard only
    )
    return out


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("draw_shares")
    return _draw(tmp, "plain"), _draw(tmp, "shared")


NAMES = ["f0", "f0b", "f1", "f1b"]


@pytest.mark.parametrize("name", NAMES)
def test_png_pixels_equal_without_the_shortcuts(drawn, name):
    plain, shared = drawn
    a = np.asarray(Image.open(plain / f"{name}.png"))
    b = np.asarray(Image.open(shared / f"{name}.png"))
    assert a.shape == b.shape
    assert np.array_equal(a, b)


@pytest.mark.parametrize("name", NAMES)
def test_pdf_bytes_equal_without_the_shortcuts(drawn, name):
    plain, shared = drawn
    assert (plain / f"{name}.pdf").read_bytes() == (shared / f"{name}.pdf").read_bytes()


def test_new_view_limits_are_drawn(drawn):
    """The second save (other limits) differs from the first: the ticks kept by an axis are
    not reused once its view changed (else the test above could pass on stale ticks)."""
    _, shared = drawn
    a = np.asarray(Image.open(shared / "f0.png"))
    b = np.asarray(Image.open(shared / "f0b.png"))
    assert not np.array_equal(a, b)
