"""Progress on stderr: :class:`ProgressBar` for jobs (``Runner.map(..., progress=bar)``) and
:class:`PlanProgress` for one plan's IGs (a ``progress`` callback of ``hgaplan.plan``)."""

from __future__ import annotations

import sys
import time
from typing import Optional

from .formatting import duration


class ProgressBar:
    """Progress of ``total`` jobs on ``stream`` (stderr): a tqdm bar redrawn in place on a terminal;
    elsewhere (a log file, a pipe, CI) plain lines ``label: 12/40 jobs, 1m05s`` at every tenth and
    at the end, never a carriage return. Call it as a :data:`ProgressFn` (``bar(done, total)``);
    it closes itself when ``done == total``, or call :meth:`close`.
    """

    def __init__(self, label: str, total: Optional[int] = None, stream=None, unit: str = "jobs"):
        self.label, self.total, self.unit = label, total, unit
        self.stream = sys.stderr if stream is None else stream
        self.done = 0
        self._start = time.monotonic()
        self._bar = None
        self._tenth = 0  # tenths of the total already reported (off a terminal)
        self._closed = False
        self.terminal = _is_terminal(self.stream)

    def __call__(self, done: int, total: int) -> None:
        if self._closed:
            return
        self.total = total
        if self.terminal:
            if self._bar is None:
                from tqdm import tqdm

                self._bar = tqdm(total=total, desc=self.label, unit=self.unit, file=self.stream, dynamic_ncols=True,
                                 leave=True)
            self._bar.update(done - self.done)
        elif total > 0 and (10 * done // total > self._tenth or done == total):
            self._tenth = 10 * done // total
            self.stream.write(f"{self.label}: {done}/{total} {self.unit}, {duration(time.monotonic() - self._start)}\n")
            self.stream.flush()
        self.done = done
        if done >= total:
            self.close()

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        if self._bar is not None:
            self._bar.close()
        self.stream.flush()


def progress_bar(label: str, total: Optional[int] = None, stream=None, unit: str = "jobs") -> ProgressBar:
    """A :class:`ProgressBar` for ``Runner.map(..., progress=progress_bar("planning"))``."""
    return ProgressBar(label, total, stream, unit)


def text_progress(label: str, stream=None) -> ProgressBar:
    """The former name of :func:`progress_bar` (it was a hand-drawn bar that wrote '\\r' into logs),
    kept so that callers written against it get the same tqdm bar."""
    return ProgressBar(label, None, stream)


def _is_terminal(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False


class PlanProgress:
    """The plan's progress over its IGs on stderr, as a ``progress`` callback of ``hgaplan.plan``
    (a :class:`ProgressBar` in IGs: redrawn on a terminal, a few plain lines otherwise). Call
    :meth:`close` when the plan returns."""

    def __init__(self, label: str = "planning", stream=None) -> None:
        self.label, self.stream = label, stream
        self.bar: Optional[ProgressBar] = None

    def __call__(self, event: dict) -> None:
        if event.get("event") != "goal_finished":
            return
        if self.bar is None:
            self.bar = progress_bar(self.label, event["goal_count"], self.stream, unit="IGs")
        # Backtracking can step back: the bar shows the furthest IG solved so far.
        self.bar(max(self.bar.done, event["goal_index"] + 1), event["goal_count"])

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
