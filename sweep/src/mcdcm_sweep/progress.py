"""Progress of a sweep on stderr, in the style of `mcdcm run`'s (`crates/cli/src/progress.rs`).

On a terminal (stdout and stderr both terminals) a bar that each finished case redraws in place
with a carriage return; otherwise — stdout or stderr redirected to a file or a pipe, a CI log —
one line of its own each time another tenth of the cases is done, so a sweep of any size writes
at most ten progress lines and no carriage return:

    run: [########            ]  40.0% 205/512 cases, 431.2 s, 0.475 cases/s
"""

from __future__ import annotations

import sys
import time
from typing import Optional, TextIO


def _isatty(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False


def interactive(stream: Optional[TextIO] = None) -> bool:
    """Whether progress may be a bar: stdout and `stream` (default stderr) are terminals."""
    return _isatty(sys.stdout) and _isatty(sys.stderr if stream is None else stream)


def line(label: str, done: int, total: int, unit: str, elapsed_s: float, width: int) -> str:
    """The message after `done` of `total` items in `elapsed_s` seconds, with a bar of `width`
    characters."""
    f = min(max(done / total, 0.0), 1.0) if total > 0 else 1.0
    filled = min(round(f * width), width)
    rate = f"{done / elapsed_s:.3g} {unit}/s" if elapsed_s > 0 else f"- {unit}/s"
    return (
        f"{label}: [{'#' * filled}{' ' * (width - filled)}] {100 * f:5.1f}% "
        f"{done}/{total} {unit}, {elapsed_s:.1f} s, {rate}"
    )


class Reporter:
    """Reports `done` of `total` items (`unit`, e.g. "cases") under `label`.

    `tty` overrides the terminal test (None: :func:`interactive` of `stream`)."""

    def __init__(self, total: int, unit: str = "cases", label: str = "run",
                 stream: Optional[TextIO] = None, tty: Optional[bool] = None):
        self.total = total
        self.unit = unit
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        self.tty = interactive(self.stream) if tty is None else tty
        self.t0 = time.perf_counter()
        self.tenths = 0  # tenths of the total already reported off a terminal
        self.open = False

    def update(self, done: int) -> None:
        elapsed = time.perf_counter() - self.t0
        if self.tty:
            self.stream.write("\r\x1b[2K" + line(self.label, done, self.total, self.unit, elapsed, 30))
            self.open = True
        else:
            tenths = 10 if self.total <= 0 else min(10 * done // self.total, 10)
            if tenths <= self.tenths:
                return
            self.tenths = tenths
            self.stream.write(line(self.label, done, self.total, self.unit, elapsed, 20) + "\n")
        self.stream.flush()

    def finish(self) -> None:
        """Ends the bar's line on a terminal (before a summary line)."""
        if self.open:
            self.stream.write("\n")
            self.stream.flush()
            self.open = False
