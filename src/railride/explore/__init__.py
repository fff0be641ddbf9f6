"""Interactive explorer: ``railride explore``, a local web app over the ride-index engine.

:mod:`railride.explore.engine` holds the computations (no web stack); the Bokeh server app
(:mod:`railride.explore.app`, served by :mod:`railride.explore.server`) is imported only by
:func:`serve`, so ``import railride`` and ``import railride.explore`` stay free of Bokeh.
"""

from __future__ import annotations

from typing import Any

__all__ = ["MISSING_EXTRA", "serve"]

#: What to do when the explorer's web stack (the ``explore`` extra) is not installed.
MISSING_EXTRA = (
    "the explorer needs the optional packages bokeh and threadpoolctl: "
    "pip install 'railride[explore]'"
)


def _require_extra() -> None:
    for module in ("bokeh", "threadpoolctl"):
        try:
            __import__(module)
        except ImportError as exc:
            raise ImportError(f"{MISSING_EXTRA} ({exc})") from exc


def serve(*args: Any, **kwargs: Any) -> None:
    """Start the explorer's web server (see :func:`railride.explore.server.serve`).

    Parameters
    ----------
    *args, **kwargs : object
        Passed to :func:`railride.explore.server.serve` (vehicle, floor points, host, port, ...).

    Raises
    ------
    ImportError
        If the ``explore`` extra (bokeh, threadpoolctl) is not installed; the message says how
        to install it.
    """
    _require_extra()
    from .server import serve as _serve

    _serve(*args, **kwargs)
