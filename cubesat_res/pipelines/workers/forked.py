"""Forked helper processes of a run (the MCAP writer, the chart drawer): where, start, signals, clean exit.

Opt-in (``simulate --worker-processes``) and Linux only (:func:`helpers_supported`): the parent has numpy,
numba and a scenario loaded when it forks, which is safe with Linux's ``fork`` and not on macOS (where
``fork`` of a process that has loaded system frameworks may crash; Python's default there is ``spawn``).

A child is forked with a pipe to the parent. In the child, :func:`child_setup` closes the parent's end
(so that the pipe reads EOF once the parent is gone) and ignores SIGINT and SIGTERM: a Ctrl-C, or a
SIGTERM sent to the whole process group (a CI job timeout), reaches the children too, and it is the
parent that decides what to keep (it finishes the MCAP with what was logged, stops the charts after
the current one).

Exit: the pipeline closes and joins its children before it returns or raises. Should a parent exit with
a child still running (a caller that never finished a sink), the parent's end of the pipe is closed by a
``multiprocessing.util.Finalize`` with an exit priority: multiprocessing runs those before it terminates
and joins its children, whatever the order of the ``atexit`` handlers, so the child reads EOF and ends
(a child ignores the SIGTERM of that termination).
"""

from __future__ import annotations

import multiprocessing
import multiprocessing.util
import signal
import sys
from typing import Callable

#: ``multiprocessing.util.Finalize`` exit priority of closing a child's pipe: >= 0 runs before the
#: children are terminated and joined at the interpreter's exit.
_EXIT_PRIORITY = 10


def helpers_supported() -> bool:
    """Whether helper processes may be forked here: Linux, where ``fork`` is available and safe."""
    return sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods()


def _close(conn) -> None:
    try:
        conn.close()
    except OSError:
        pass


class Child:
    """``target(conn, parent_end, *args)`` forked; :attr:`conn` is the parent's end of the pipe."""

    def __init__(self, target: Callable, *args, name: str):
        ctx = multiprocessing.get_context("fork")
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=target, args=(child, self.conn, *args), daemon=True, name=name)
        self.proc.start()
        child.close()
        # closes the pipe at the interpreter's exit, before multiprocessing joins the children
        self._close_pipe = multiprocessing.util.Finalize(None, _close, args=(self.conn,), exitpriority=_EXIT_PRIORITY)

    def end(self, timeout_s: float = 30.0) -> None:
        """Close the pipe (the child reads EOF and ends) and join the child; kill it if it does not end."""
        self._close_pipe()  # runs once, and leaves the exit registry
        self.proc.join(timeout_s)
        if self.proc.is_alive():
            self.proc.kill()
            self.proc.join()


def child_setup(parent_end) -> None:
    """First thing in a child: close the parent's end of the pipe, leave the signals to the parent."""
    parent_end.close()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
