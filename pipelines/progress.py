"""Progress of long commands, on stderr (stdout keeps the table or the one JSON object).

On a terminal: one bar redrawn in place, with counts, rate and time left. Otherwise (a log, a
pipe, CI): plain lines "[k/n] label: info (rate, time left)", at most one a second plus the
first and the last, so a log stays readable.

Contents
--------
- `Progress(label, stream, interval)`: `update(k, n, info)`, `close()`, a context manager.
- `run_steps(steps, progress)`: the parts of a report one after the other, progress after each.
"""

from __future__ import annotations

import sys
import time


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


class Progress:
    """Report k of n steps of `label` done; `update(k, n, info)` after each step, `close()` at the end.

    The rate and the time left are over the steps done in this run (the first step's set-up
    included, so they are conservative at the start)."""

    def __init__(self, label: str, stream=None, interval: float = 1.0, width: int = 24):
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.interval = interval
        self.width = width
        self.t0 = time.monotonic()
        self.last = -float("inf")
        self.open_line = False
        self.k = 0

    def line(self, k: int, n: int, info: str = "") -> str:
        """The text of one report (without bar)."""
        dt = time.monotonic() - self.t0
        rate = k / dt if dt > 0 else 0.0
        left = (n - k) / rate if rate > 0 else float("nan")
        tail = f"{rate:.3g}/s" + (f", {_clock(left)} left" if k < n and left == left else f", {_clock(dt)} in all"
                                  if k >= n else "")
        return f"[{k}/{n}] {self.label}" + (f": {info}" if info else "") + f" ({tail})"

    def update(self, k: int, n: int, info: str = "") -> None:
        now = time.monotonic()
        if k < self.k:  # a new run of steps under the same label (the next descent): a new clock
            self.t0 = now
        self.k = k
        if not (k <= 1 or k >= n or now - self.last >= self.interval):
            return
        self.last = now
        if self.tty:
            filled = int(self.width * min(k, n) / max(n, 1))
            bar = "#" * filled + "." * (self.width - filled)
            self.stream.write(f"\r\x1b[K{bar} {self.line(k, n, info)}")
            self.open_line = k < n
            if not self.open_line:
                self.stream.write("\n")
        else:
            self.stream.write(self.line(k, n, info) + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self.open_line:
            self.stream.write("\n")
            self.stream.flush()
            self.open_line = False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def run_steps(steps, progress=None) -> dict:
    """{label: fn()} of steps [(label, fn)], one after the other, progress(done, total, label)
    after each (a report's parts)."""
    parts = {}
    for k, (label, fn) in enumerate(steps):
        parts[label] = fn()
        if progress:
            progress(k + 1, len(steps), label)
    return parts
