"""``simulate``'s charts drawn by a forked child process that imports matplotlib while the run integrates.

Used by ``simulate --worker-processes`` on Linux (:func:`cubesat_res.pipelines.workers.forked.helpers_supported`).

:class:`ChartWorker` is forked at the start of a run; the child imports matplotlib and
:mod:`cubesat_res.outputs.charts.simulate` at once (about half a second that then overlaps the
integration) and waits. :meth:`ChartWorker.draw` sends it the finished result; the child draws each
chart of :data:`~cubesat_res.outputs.charts.simulate.CHARTS` with
:func:`~cubesat_res.outputs.charts.simulate.write_chart` (the same PNG files, written atomically) and
reports them one by one.

- A chart that fails is reported as failed, the others are drawn (as in one process).
- A ``KeyboardInterrupt`` / ``Terminated`` raised while drawing a chart stops the drawing; ``draw``
  raises it in the parent with the charts completed before it.
- The child leaves SIGINT and SIGTERM to the parent (:mod:`cubesat_res.pipelines.workers.forked`): a Ctrl-C in the
  parent while it waits asks the child to stop after the chart it is drawing, so that no
  half-written PNG is left, and ``draw`` raises it with the charts completed.
- :meth:`ChartWorker.close` (no charts wanted after all) ends the child; a parent that dies closes
  the pipe and the child exits.
"""

from __future__ import annotations

from cubesat_res.pipelines.workers.forked import Child, child_setup


def _serve(conn, parent_end) -> None:
    child_setup(parent_end)
    from cubesat_res.outputs.charts import simulate as plots_simulate
    from cubesat_res.outputs.charts.figures import pyplot

    pyplot()  # the import that this process exists to take off the critical path
    try:
        msg = conn.recv()
    except EOFError:
        return
    if msg[0] != "draw":
        return
    _, result, out_dir, name = msg
    for suffix in plots_simulate.CHARTS:
        try:
            if conn.poll() and conn.recv()[0] == "stop":
                conn.send(("stopped", None, None))
                return
        except (EOFError, OSError):  # the parent is gone
            return
        try:
            path = plots_simulate.write_chart(suffix, result, out_dir, name)
        except KeyboardInterrupt as exc:  # also Terminated
            conn.send(("interrupt", suffix, exc))
            return
        except Exception as exc:  # noqa: BLE001 - a chart must not cost the other outputs
            conn.send(("failed", suffix, f"{type(exc).__name__}: {' '.join(str(exc).split())}"))
            continue
        conn.send(("chart", suffix, path))
    conn.send(("done", None, None))


class ChartWorker:
    """A forked child that draws the charts of one run (see the module docstring)."""

    def __init__(self):
        self._child = Child(_serve, name="charts")
        self._conn = self._child.conn

    def draw(self, result, out_dir, name: str, charts: list, failed: list) -> None:
        """Draw the charts of ``result``; append each PNG path to ``charts`` and each ``(suffix, reason)`` of a
        failed chart to ``failed`` as they complete. Raises an interrupt raised while drawing, or a Ctrl-C
        that arrives while waiting (after the child stopped)."""
        self._conn.send(("draw", result, out_dir, name))
        pending = None
        while True:
            try:
                kind, suffix, value = self._conn.recv()
            except KeyboardInterrupt as exc:  # Ctrl-C / SIGTERM here: stop after the current chart
                pending = exc
                try:
                    self._conn.send(("stop",))
                except OSError:  # the child has ended already
                    pass
                continue
            except EOFError:
                self.close()
                raise RuntimeError("the chart process ended unexpectedly") from None
            if kind == "chart":
                charts.append(value)
            elif kind == "failed":
                failed.append((suffix, value))
            else:
                self.close()
                if kind == "interrupt":
                    raise value
                if pending is not None:
                    raise pending
                return

    def close(self) -> None:
        """End the child (it draws nothing more; idempotent)."""
        self._child.end()
