"""Keep Ctrl-C and SIGTERM out of sections that must run whole: the one deferral helper.

A block of samples is derived, reduced and logged as one unit, an ensemble batch is evaluated whole:
inside :func:`deferred` the Python handlers of SIGINT and SIGTERM only record the signal; on leaving
the section the previous handlers are restored and a recorded signal is handed to its handler then,
so its ``KeyboardInterrupt`` (or :class:`cubesat_res.errors.Terminated`) is raised right after the
section, never half-way through it. With ``deliver=False`` the caller chooses the moment
(:meth:`Held.deliver`, e.g. after it has handed the finished batch on); a section that raises still
delivers at once. (Masking the signals would not do: any thread, e.g. a BLAS worker, may take them.)
Outside the main thread it does nothing (Python runs signal handlers in the main thread only); a
signal the process ignores (``SIG_IGN``) stays ignored. Nothing outlives the section: the record is
the :class:`Held` object of that one ``with``.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
from typing import Iterator, Optional

_SIGNALS = tuple(s for s in (signal.SIGINT, getattr(signal, "SIGTERM", None)) if s is not None)


class Held:
    """The signal recorded inside one :func:`deferred` section (the first one), and its handler."""

    def __init__(self) -> None:
        self.signum: Optional[int] = None
        self._handlers: dict = {}

    def _record(self, signum, frame) -> None:
        if self.signum is None:
            self.signum = signum

    def deliver(self) -> None:
        """Hand the recorded signal, if any, to the handler that was installed before the section (once)."""
        s, self.signum = self.signum, None
        if s is None:
            return
        handler = self._handlers.get(s)
        if callable(handler):
            handler(s, None)  # raises KeyboardInterrupt / Terminated here
        elif handler == signal.SIG_DFL:
            os.kill(os.getpid(), s)  # the default action, now that it is restored


@contextlib.contextmanager
def deferred(*, deliver: bool = True) -> Iterator[Held]:
    """Run the ``with`` body with SIGINT and SIGTERM held back until it ends.

    Parameters
    ----------
    deliver : bool
        Deliver a held signal on leaving the section (default); False leaves it to :meth:`Held.deliver`.
    """
    held = Held()
    if threading.current_thread() is not threading.main_thread():
        yield held
        return
    held._handlers = {s: signal.signal(s, held._record) for s in _SIGNALS if signal.getsignal(s) is not signal.SIG_IGN}
    ok = False
    try:
        yield held
        ok = True
    finally:
        for s, h in held._handlers.items():
            signal.signal(s, h)
        if deliver or not ok:
            held.deliver()
