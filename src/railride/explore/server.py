"""The explorer's web server: a Bokeh application whose sessions share one
:class:`railride.explore.engine.Explorer` (:func:`make_application`), served on a port
(:func:`serve`, what ``railride explore`` runs).
"""

from __future__ import annotations

import functools
import gc
import sys
from collections.abc import Callable

from bokeh.application import Application
from bokeh.application.handlers.function import FunctionHandler

from ..parameters import Vehicle
from .app import ExplorerApp
from .engine import Explorer, state_from_query

__all__ = ["freeze_startup_objects", "make_application", "no_nagle", "serve"]


def freeze_startup_objects() -> int:
    """Leave the objects made so far out of every later garbage collection (``gc.freeze``).

    Bokeh, pandas and the engine leave ~160,000 objects that the cyclic collector tracks
    and that live as long as the server: a full (generation-2) collection walked them all,
    a 60-100 ms pause of the server that, when it fell into a design change, delayed its
    repaint by as much (benchmarks/README.md, explorer, fourth pass). After the freeze a full
    collection walks only the sessions' own objects (~6,000 a page: 1-6 ms). Frozen objects
    are never collected as cycles (their reference counts still free them): call this once,
    after start-up.

    Returns
    -------
    int
        The number of objects frozen.
    """
    gc.collect()
    gc.freeze()
    return gc.get_freeze_count()


def no_nagle() -> None:
    """Send the explorer's WebSocket frames at once (``TCP_NODELAY`` on every connection).

    Tornado leaves Nagle's algorithm on for WebSockets and Bokeh does not turn it off. A Bokeh
    message is several frames written one after the other (header, metadata, content,
    buffers): with Nagle's algorithm a small frame waits until the one before it is
    acknowledged, and the browser delays that acknowledgement (40 ms on Linux). A design
    change's bundle reached the page 40 ms late in about half of the key presses measured
    (benchmarks/README.md, explorer, fourth pass). Patches Bokeh's ``WSHandler.open`` of
    this process once; idempotent.
    """
    from bokeh.server.views.ws import WSHandler

    if not getattr(WSHandler.open, "_railride_no_nagle", False):
        WSHandler.open = _opened_without_nagle(WSHandler.open)  # type: ignore[method-assign]


def _opened_without_nagle(opened: Callable) -> Callable:
    """``opened`` (a WebSocket handler's ``open``), turning Nagle's algorithm off first."""

    @functools.wraps(opened)
    def open_without_nagle(self, *args, **kwargs):
        self.set_nodelay(True)
        return opened(self, *args, **kwargs)

    open_without_nagle._railride_no_nagle = True  # type: ignore[attr-defined]
    return open_without_nagle


def make_application(explorer: Explorer, spectrum: str = "fra6") -> Application:
    """A Bokeh application whose sessions share ``explorer``.

    Parameters
    ----------
    explorer : Explorer
        The shared engine (grids and kernels reused by every session).
    spectrum : str
        Initial track spectrum.

    Returns
    -------
    bokeh.application.Application
    """

    def start(doc) -> None:
        request = getattr(doc.session_context, "request", None)
        arguments = getattr(request, "arguments", None) or {}
        ExplorerApp(doc, explorer, spectrum, state_from_query(arguments), views_later=True)

    return Application(FunctionHandler(start))


def serve(
    vehicle: Vehicle,
    points: dict,
    *,
    host: str = "127.0.0.1",
    port: int = 5006,
    spectrum: str = "fra6",
    show: bool = False,
    on_ready: Callable[[str], None] | None = None,
    blas_threads: int | None = 1,
) -> None:
    """Serve the explorer at ``http://host:port/`` until interrupted.

    Parameters
    ----------
    vehicle : Vehicle
        The file's design.
    points : dict of str to FloorPoint
        Named floor points (may be empty: the point is then given by x and y).
    host : str
        Address to listen on (default the loopback interface only).
    port : int
        TCP port, 1-65535.
    spectrum : str
        Initial track spectrum.
    show : bool
        Open the page in the default browser.
    on_ready : callable, optional
        Called with the URL once the server listens.
    blas_threads : int or None
        Threads of the BLAS pool (``None``: as numpy starts it). One by default: the explorer's
        products are small, and on a loaded 2-core machine a second BLAS thread made a
        design change 5x slower (benchmarks/README.md).

    Raises
    ------
    ValueError
        For a bad port or thread count, or an address the server cannot listen on.
    """
    from bokeh.server.server import Server

    if isinstance(port, bool) or not isinstance(port, int) or not 0 < port < 65536:
        raise ValueError(f"--port = {port!r}: expected a TCP port 1-65535")
    if blas_threads is not None:
        from threadpoolctl import threadpool_limits

        if isinstance(blas_threads, bool) or not isinstance(blas_threads, int) or blas_threads < 1:
            raise ValueError(
                f"--blas-threads = {blas_threads!r}: expected a number of threads >= 1 "
                "(0 on the command line: numpy's default)"
            )
        threadpool_limits(limits=blas_threads, user_api="blas")
    # the explorer's worker thread gets the GIL within 0.5 ms, not Python's 5 ms: its matrix
    # product (without the GIL) starts while this thread builds the page's tables
    sys.setswitchinterval(5e-4)
    no_nagle()
    explorer = Explorer(vehicle, points)
    first = next(iter(points.values()), None) or explorer.custom_point(vehicle.L / 2, 0.0)
    explorer.evaluate({}, first, spectrum)  # grid and kernel ready before the first page
    import bokeh.server.views.ws  # noqa: F401 (its objects frozen with the rest)

    freeze_startup_objects()
    try:
        server = Server(
            {"/": make_application(explorer, spectrum)},
            address=host,
            port=port,
            allow_websocket_origin=[f"{host}:{port}", f"localhost:{port}", f"127.0.0.1:{port}"],
            num_procs=1,
        )
        server.start()
    except OSError as exc:  # e.g. the port is taken
        raise ValueError(f"--host/--port = {host}:{port}: cannot listen there ({exc})") from None
    url = f"http://{host}:{port}/"
    if on_ready is not None:
        on_ready(url)
    if show:
        server.io_loop.add_callback(server.show, "/")
    server.io_loop.start()
