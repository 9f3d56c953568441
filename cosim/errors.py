"""The one exception family of cosim.

Library code raises these; only :mod:`cosim.cli` maps them to exit codes (see the contract:
2 bad input, 3 no plan, 1 internal failure).
"""

from __future__ import annotations


class CosimError(Exception):
    """Base of every error cosim raises on purpose."""

    exit_code = 1


class InputError(CosimError):
    """Bad input from the user: a file, a field or a flag. Exit code 2.

    Parameters
    ----------
    source : str
        The file (or ``"--flag"``) the bad value came from.
    field : str
        The dotted path of the offending field, e.g. ``uavs[1].position``.
    message : str
        What is wrong, in a few words.
    """

    exit_code = 2

    def __init__(self, source: str, field: str, message: str) -> None:
        self.source = str(source)
        self.field = field
        self.message = message
        super().__init__(f"{self.source}: {field}: {message}" if field else f"{self.source}: {message}")


class ScenarioError(InputError):
    """A scenario file that cannot be read or does not validate."""


class NoPlanError(CosimError):
    """A planner found no plan: infeasible, no path, or a solver limit. Exit code 3."""

    exit_code = 3


class FlightError(CosimError):
    """The flight layer could not be set up (e.g. a broken aircraft model). Exit code 1."""


class RecordError(CosimError):
    """A log could not be written or read."""


class NotBuiltError(CosimError):
    """A subcommand whose engine has not landed yet. Exit code 1, never made-up results."""


class RunInterrupted(CosimError):
    """A run stopped by Ctrl-C or SIGTERM; its log was finished. Exit code 130."""

    exit_code = 130


class RunFailed(CosimError):
    """A run that failed mid-flight; its log was finished with what it had. Exit code 1."""
