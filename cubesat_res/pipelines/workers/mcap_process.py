"""A streaming MCAP sink run in a forked child process, so that the log is encoded beside the integration.

:class:`ForkedSink` has the interface of :class:`cubesat_res.outputs.mcap.simulate.SimulationLog`
(``sink(chunk, windows)``, :meth:`~ForkedSink.finish`, :meth:`~ForkedSink.abort`): the parent
pickles each block down a pipe and goes on integrating while the child builds and compresses the
messages. The file is the same byte for byte: the child runs the same ``SimulationLog`` on the same
blocks in the same order.

- The log is created in the child; an error there (e.g. a folder that cannot be written) is raised
  by the constructor, in the parent, as before.
- An error while logging a block is raised by the next :meth:`~ForkedSink.finish` (the parent does not
  wait for each block); the parent then aborts, as for an error in the block.
- The child leaves SIGINT and SIGTERM to the parent (:mod:`cubesat_res.pipelines.workers.forked`): it is the
  parent that decides to finish the file (with what was logged) or to remove it. If the parent dies,
  the pipe closes and the child removes the partial file.

Used by ``simulate --worker-processes`` on Linux (:func:`cubesat_res.pipelines.workers.forked.helpers_supported`).
"""

from __future__ import annotations

from typing import Callable

from cubesat_res.pipelines.workers.forked import Child, child_setup


def _serve(conn, parent_end, make: Callable) -> None:
    child_setup(parent_end)
    try:
        log = make()
    except BaseException as exc:  # noqa: BLE001 - reported to the parent, raised there
        conn.send(("error", exc))
        return
    conn.send(("ok", None))
    error = None
    while True:
        try:
            msg = conn.recv()
        except EOFError:  # the parent is gone: no half-written output
            log.abort()
            return
        kind = msg[0]
        if kind == "block":
            if error is None:
                try:
                    log(msg[1], msg[2])
                except BaseException as exc:  # noqa: BLE001
                    error = exc
        elif kind == "finish":
            if error is not None:
                conn.send(("error", error))
                error = None
                continue
            try:
                path = log.finish()
            except BaseException as exc:  # noqa: BLE001 - the parent may ask again or abort
                conn.send(("error", exc))
                continue
            conn.send(("ok", path))
            return
        else:  # abort
            try:
                log.abort()
            finally:
                conn.send(("ok", None))
            return


class ForkedSink:
    """``make()`` (a :class:`~cubesat_res.outputs.mcap.simulate.SimulationLog`) run in a forked child."""

    def __init__(self, make: Callable):
        self._child = Child(_serve, make, name="mcap-log")
        self._conn = self._child.conn
        self._closed = False
        try:
            self._reply()
        except BaseException:
            self.close()
            raise

    def _reply(self):
        try:
            kind, value = self._conn.recv()
        except EOFError:
            raise RuntimeError("the MCAP writer process ended unexpectedly") from None
        if kind == "error":
            raise value
        return value

    def __call__(self, chunk, windows) -> None:
        self._conn.send(("block", chunk, windows))

    def finish(self):
        """Finish the file in the child; its path. Raises what went wrong in the child (it stays open)."""
        self._conn.send(("finish",))
        path = self._reply()
        self.close()
        return path

    def abort(self) -> None:
        """Remove the partial file."""
        if self._closed:
            return
        try:
            self._conn.send(("abort",))
            self._reply()
        except (OSError, RuntimeError):  # the child is gone already
            pass
        self.close()

    def close(self) -> None:
        """End the child (idempotent); one that has not finished the file removes it (it reads EOF)."""
        self._closed = True
        self._child.end()
