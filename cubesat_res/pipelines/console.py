"""What a command's pipeline hands back to the command line: its text, its files and its verdict, as data.

A pipeline writes its report through a :class:`Console`: the text is kept in order (``stdout``, ``stderr``)
and, when the CLI gives sinks, passed on as it is produced, so a report printed before a later phase fails
or is interrupted is still seen. :class:`CommandReport` is what the pipeline returns: the exit status
(0, or 1 for a verdict) and the verdict error to show (a ``FAIL:``/``MISSED:`` line), the files written and
the analysis result. Nothing here prints by itself or knows about typer.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Optional

from cubesat_res.errors import CubesatResError, attach_source


class Console:
    """The text of one command run: ``stdout`` (report chunks) and ``stderr`` (one line each), in order.

    Parameters
    ----------
    stdout, stderr : callable, optional
        Called with each chunk (stdout, ending in a newline) or line (stderr, without one) as it is produced.
    """

    def __init__(self, stdout: Optional[Callable[[str], Any]] = None, stderr: Optional[Callable[[str], Any]] = None):
        self._stdout_sink, self._stderr_sink = stdout, stderr
        self.stdout: list[str] = []
        self.stderr: list[str] = []

    def emit(self, text: str) -> None:
        """A report on stdout, ended by one newline unless it already ends in one."""
        chunk = text if text.endswith("\n") else text + "\n"
        self.stdout.append(chunk)
        if self._stdout_sink is not None:
            self._stdout_sink(chunk)

    def echo(self, line: str) -> None:
        """A line on stdout, always followed by a newline."""
        self.stdout.append(line + "\n")
        if self._stdout_sink is not None:
            self._stdout_sink(line + "\n")

    def note(self, line: str) -> None:
        """One line on stderr (``wrote …``, warnings, ``MISSED:`` lines)."""
        self.stderr.append(line)
        if self._stderr_sink is not None:
            self._stderr_sink(line)

    def report(
        self, *, exit_code: int = 0, failure: Optional[CubesatResError] = None, files=(), result: Any = None
    ) -> "CommandReport":
        """The :class:`CommandReport` of this run."""
        return CommandReport(
            stdout="".join(self.stdout),
            stderr=tuple(self.stderr),
            exit_code=exit_code,
            failure=failure,
            files=tuple(Path(p) for p in files if p is not None),
            result=result,
        )


@dataclass(frozen=True)
class CommandReport:
    """The outcome of a command's pipeline.

    ``stdout`` and ``stderr`` are the text it produced (already passed to the console's sinks), ``files``
    the files it completed, ``exit_code`` 0 or 1 (a verdict), ``failure`` a verdict error the CLI shows as
    its one line (``MISSED: …``) with that error's exit code, ``result`` the analysis result.
    """

    stdout: str = ""
    stderr: tuple[str, ...] = ()
    exit_code: int = 0
    failure: Optional[CubesatResError] = None
    files: tuple[Path, ...] = field(default_factory=tuple)
    result: Any = None


def from_source(pipeline: Callable[..., CommandReport]) -> Callable[..., CommandReport]:
    """A pipeline ``pipeline(scenario, source, ...)``: a domain error an analysis raises about the scenario
    (``exc.source`` its name) is attributed to its file ``source`` (when given)."""

    @functools.wraps(pipeline)
    def run(scenario, source, *args, **kwargs) -> CommandReport:
        if source is None:
            return pipeline(scenario, source, *args, **kwargs)
        with attach_source(scenario.name, source):
            return pipeline(scenario, source, *args, **kwargs)

    return run
