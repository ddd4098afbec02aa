"""Screenshots of HTML pages in headless Chromium (for the gallery and the tests).

The interactive view draws with WebGL; headless Chromium without a GPU
renders it in software (SwiftShader), so a screenshot shows what a browser
shows.  :func:`screenshot` opens a local file with no network and no user
profile and waits a few seconds of virtual time for the page's scripts.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from ..errors import TensegError
from ..io.atomic import atomic_write

__all__ = ["CHROMIUM_NAMES", "find_chromium", "screenshot"]

#: Executables tried, in order, by :func:`find_chromium`.
CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")

_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
          "--disable-background-networking", "--disable-component-update", "--disable-sync",
          "--hide-scrollbars", "--mute-audio")


def find_chromium() -> str | None:
    """The path of a Chromium (or Chrome) executable, ``$CHROMIUM`` first; None if there is none."""
    given = os.environ.get("CHROMIUM")
    if given:
        return given if os.access(given, os.X_OK) else None
    for name in CHROMIUM_NAMES:
        found = shutil.which(name)
        if found:
            return found
    return None


def screenshot(html: str | os.PathLike[str], png: str | os.PathLike[str], *,
               size: tuple[int, int] = (1400, 1000), wait_ms: int = 5000,
               chromium: str | None = None, timeout_s: float = 120.0) -> Path:
    """Open the local page ``html`` in headless Chromium and save a PNG of the window.

    Parameters
    ----------
    html, png : path
        The page (a local file) and the screenshot to write.
    size : (int, int)
        Window width and height in pixels (the whole screenshot).
    wait_ms : int
        Virtual time the page's scripts get before the picture is taken.
    chromium : str, optional
        The executable (default :func:`find_chromium`).
    timeout_s : float
        Wall-clock limit of the browser run.

    Returns
    -------
    pathlib.Path
        ``png``.

    Raises
    ------
    TensegError
        No Chromium, the page does not exist, or the browser failed or wrote nothing.
    OutputError
        ``png`` cannot be written (:func:`tenseg.io.atomic.atomic_write`).
    """
    exe = chromium or find_chromium()
    if exe is None:
        raise TensegError("no Chromium found (tried $CHROMIUM, " + ", ".join(CHROMIUM_NAMES)
                          + "); install chromium to take screenshots")
    page = Path(html).resolve()
    if not page.is_file():
        raise TensegError(f"cannot screenshot {html}: no such file")
    with tempfile.TemporaryDirectory(prefix="tenseg-chromium-") as profile:
        # the browser writes into its scratch folder; the picture is then written atomically
        tmp = Path(profile) / "screenshot.png"
        cmd = [exe, *_FLAGS, f"--user-data-dir={profile}", f"--screenshot={tmp}",
               f"--window-size={int(size[0])},{int(size[1])}",
               f"--virtual-time-budget={int(wait_ms)}", page.as_uri()]
        try:
            run = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s,
                                 check=False)
        except subprocess.TimeoutExpired:
            raise TensegError(f"Chromium took more than {timeout_s:g} s to screenshot "
                              f"{html}") from None
        if run.returncode != 0 or not tmp.is_file() or tmp.stat().st_size == 0:
            tail = (run.stderr.strip().splitlines() or ["no message"])[-1]
            raise TensegError(f"Chromium could not screenshot {html} (exit {run.returncode}: "
                              f"{tail})")
        atomic_write(png, tmp.read_bytes())
    return Path(png)
