"""Helpers to drive the explorer in a real browser (its tests and its latency benchmark).

Playwright for Python drives a Chromium that the system provides (Debian's ``chromium``
package); Playwright's own browser download is never used. Nothing here imports Playwright or
Bokeh at module level.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

__all__ = [
    "CHROMIUM_ARGS",
    "JS_MODEL",
    "JS_READY",
    "ExplorerServer",
    "find_chromium",
    "free_port",
    "launch_chromium",
]

#: Flags for a headless Chromium on a machine without network or GPU (Playwright adds
#: ``--headless`` and a fresh ``--user-data-dir``).
CHROMIUM_ARGS = (
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
)

_CANDIDATES = (
    "/usr/lib/chromium/chromium",  # Debian's binary behind the /usr/bin/chromium wrapper
    "chromium",
    "chromium-headless-shell",
    "/usr/lib/chromium/chromium-headless-shell",
    "chromium-browser",
)

#: JavaScript: ``model(name)`` is the named Bokeh model of the page's document (``null`` before
#: the document has arrived), ``view(name)`` its view (widgets keep their DOM in a shadow root).
JS_MODEL = (
    "const model = (name) => (window.Bokeh && Bokeh.documents.length > 0) ? "
    "Bokeh.documents[0].get_model_by_name(name) : null; "
    "const view = (name) => Bokeh.index.find_one(model(name)); "
)

#: JavaScript predicate: the page shows its first design.
JS_READY = (
    "() => { " + JS_MODEL + "const s = model('state'); return s != null && s.data.json.length > 0 "
    "&& model('error') != null && view('error') != null; }"
)


def find_chromium() -> str | None:
    """Path of a Chromium executable: ``$RAILRIDE_CHROMIUM`` or a system one.

    Returns
    -------
    str or None
        None if there is none.
    """
    env = os.environ.get("RAILRIDE_CHROMIUM")
    if env:
        return env if Path(env).is_file() else None
    for name in _CANDIDATES:
        path = name if name.startswith("/") else shutil.which(name)
        if path and Path(path).is_file() and os.access(path, os.X_OK):
            return path
    return None


def launch_chromium(playwright: Any, executable: str) -> Any:
    """A headless Chromium browser through Playwright (``playwright.chromium.launch``).

    Parameters
    ----------
    playwright : playwright.sync_api.Playwright
        A started Playwright.
    executable : str
        Chromium's path (:func:`find_chromium`).

    Returns
    -------
    playwright.sync_api.Browser
    """
    return playwright.chromium.launch(
        executable_path=executable, headless=True, args=list(CHROMIUM_ARGS)
    )


def free_port() -> int:
    """A TCP port on 127.0.0.1 that is free now.

    Returns
    -------
    int
    """
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class ExplorerServer(contextlib.AbstractContextManager):
    """``railride explore`` in a child process on 127.0.0.1 (stopped on exit).

    Parameters
    ----------
    vehicle : str or Path
        Vehicle CSV.
    port : int, optional
        Default: a free port.
    env : dict, optional
        Extra environment variables of the child (e.g. BLAS thread counts).
    timeout_s : float
        How long to wait for the server to listen.
    """

    def __init__(
        self,
        vehicle: str | os.PathLike[str],
        port: int | None = None,
        env: dict[str, str] | None = None,
        timeout_s: float = 600.0,
    ) -> None:
        self.port = free_port() if port is None else port
        self.url = f"http://127.0.0.1:{self.port}/"
        cmd = [sys.executable, "-m", "railride", "explore", "--vehicle", str(vehicle)]
        cmd += ["--port", str(self.port)]
        self.proc = subprocess.Popen(
            cmd,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            env={**os.environ, **(env or {})},
        )
        deadline = time.monotonic() + timeout_s
        self.log: list[str] = []
        assert self.proc.stdout is not None  # stdout=PIPE
        while time.monotonic() < deadline:
            line = self.proc.stdout.readline()
            if not line:
                if self.proc.poll() is not None:
                    break
                continue
            self.log.append(line)
            if "serving" in line:  # keep reading, so that a full pipe never blocks the server
                threading.Thread(target=self._drain, daemon=True).start()
                return
        self.stop()
        raise RuntimeError(f"railride explore did not start: {''.join(self.log)}")

    def _drain(self) -> None:
        assert self.proc.stdout is not None  # stdout=PIPE
        with contextlib.suppress(ValueError, OSError):
            for line in self.proc.stdout:
                self.log.append(line)

    def stop(self) -> None:
        """Stop the child process (terminate, then kill after 10 s)."""
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()

    def __exit__(self, *exc) -> None:
        self.stop()
