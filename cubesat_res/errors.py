"""Domain errors. The CLI maps each to an exit code; nothing else catches them."""


class CubesatResError(Exception):
    """Base of all domain errors."""

    exit_code = 2


class ScenarioError(CubesatResError):
    """Bad input: a scenario or config that does not validate (exit code 2).

    The message is one line naming the file, the field path and the allowed values or range.
    """

    exit_code = 2


class AnalysisError(CubesatResError):
    """An analysis could not be carried out with valid input (exit code 1)."""

    exit_code = 1


class IntegrationError(AnalysisError):
    """The integrator failed (step size underflow, non-finite state)."""

    exit_code = 1


class InfeasibleError(AnalysisError):
    """A design or program found no feasible solution (exit code 1)."""

    exit_code = 1
