"""Domain errors. The CLI maps each to an exit code; nothing else catches them."""

from collections.abc import Mapping

#: Exit code of an internal error (a bug, not bad input and not a verdict): EX_SOFTWARE of sysexits.h.
EXIT_INTERNAL = 70


class CubesatResError(Exception):
    """Base of all domain errors.

    ``exit_code`` is the process exit code the CLI gives it, ``label`` the word that starts its one line
    (``error`` for bad input, ``FAIL``/``MISSED`` for a verdict).
    """

    exit_code = 2
    label = "error"


class ScenarioError(CubesatResError):
    """Bad input: a scenario or config that does not validate (exit code 2).

    The message is one line naming the file, the field path and the allowed values or range.
    """

    exit_code = 2


#: Marks a parameter name inside a :class:`ParameterError` message (see :func:`param`).
_MARK = "\x1f"


def param(name: str) -> str:
    """A parameter name inside a :class:`ParameterError` message: shown as ``name`` from the Python API,
    as the command-line flag that sets it by the CLI (``param("samples")`` -> ``samples`` or ``--samples``)."""
    return f"{_MARK}{name}{_MARK}"


class ParameterError(ScenarioError):
    """Bad input in an analysis parameter (a keyword argument of the Python API, a flag of the CLI; exit code 2).

    The message names parameters with :func:`param`; ``str(exc)`` shows their Python names, ``render(names)``
    another spelling (the CLI maps them to its flags). ``parameters`` lists the names in the order they appear.
    """

    exit_code = 2

    def __init__(self, template: str):
        self.template = template
        self.parameters = tuple(template.split(_MARK)[1::2])
        super().__init__(self.render({}))

    def render(self, names: Mapping[str, str]) -> str:
        """The message with every parameter ``p`` spelled ``names.get(p, p)``."""
        parts = self.template.split(_MARK)
        return "".join(names.get(x, x) if i % 2 else x for i, x in enumerate(parts))


class AnalysisError(CubesatResError):
    """A verdict: the design or plan fails what was asked of it (exit code 1, a ``FAIL:`` line)."""

    exit_code = 1
    label = "FAIL"


class IntegrationError(AnalysisError):
    """The integrator failed on valid input (step size underflow, non-finite state).

    Not a verdict on the design: a numerical failure the project must fix, so it exits like an internal
    error (70), with a message that says what failed.
    """

    exit_code = EXIT_INTERNAL
    label = "error"


class InfeasibleError(AnalysisError):
    """A design target or program that cannot be met (exit code 1, a ``MISSED:`` line)."""

    exit_code = 1
    label = "MISSED"



class Terminated(KeyboardInterrupt):
    """SIGTERM received (a CI job timeout, ``kill``): handled exactly like Ctrl-C, exit code 143.

    A subclass of ``KeyboardInterrupt`` so that every clean-stop path written for Ctrl-C (finish the
    MCAP, write the summary, keep finished samples) also serves SIGTERM; only the exit code differs.
    """

    exit_code = 143

    #: Set when a Terminated has been raised in this process (see :func:`pending_interrupt`).
    raised = False

    def __init__(self, *args: object) -> None:
        super().__init__(*args)
        Terminated.raised = True


def pending_interrupt() -> KeyboardInterrupt:
    """The interrupt to re-raise after a loop that caught one and returned its partial result.

    The compiled integrator stops cleanly on an interrupt and returns what it integrated; a caller that cannot
    use a partial run (a damping analysis) raises this instead: :class:`Terminated` if SIGTERM was received,
    a plain ``KeyboardInterrupt`` (Ctrl-C) otherwise, so the exit code stays 143 or 130.
    """
    return Terminated() if Terminated.raised else KeyboardInterrupt()


def interrupt_exit_code(exc: BaseException) -> int:
    """Exit code of an interrupt: 143 for SIGTERM (:class:`Terminated`), 130 for Ctrl-C."""
    return getattr(exc, "exit_code", 130)
