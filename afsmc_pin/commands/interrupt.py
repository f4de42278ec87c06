"""SIGINT/SIGTERM during a run: stop at the next control step and keep what was logged."""

from __future__ import annotations

import signal
from types import FrameType, TracebackType
from typing import Any


class StopOnSignal:
    """A ``with`` block in which SIGINT and SIGTERM ask the running simulation to stop.

    The object is the ``stop`` callable of :meth:`Simulator.run`: True once a signal came.
    The run then ends at its next control step, its partial log is written as usual (meta
    ``partial: true``, status ``interrupted``) and the command exits with 128 + the signal
    number (130 for Ctrl-C, 143 for SIGTERM). A second signal stops at once
    (``KeyboardInterrupt``); the results files are written atomically, so none is left
    half-written.
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        #: the first signal received, or None
        self.received: int | None = None
        self._previous: dict[int, Any] = {}

    def __call__(self) -> bool:
        """Whether a signal asked the run to stop."""
        return self.received is not None

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.received is not None:
            raise KeyboardInterrupt
        self.received = signum

    def __enter__(self) -> StopOnSignal:
        for number in self.SIGNALS:
            self._previous[number] = signal.signal(number, self._handle)
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        for number, handler in self._previous.items():
            signal.signal(number, handler)

    @property
    def exit_code(self) -> int:
        """128 + the signal number (the shell's convention for a process a signal ended)."""
        return 128 + int(self.received or 0)

    @property
    def name(self) -> str:
        """Name of the signal received (``SIGINT``, ``SIGTERM``)."""
        return signal.Signals(self.received).name if self.received else ""
