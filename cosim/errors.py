"""The one exception family of cosim, and the exit codes it maps to.

Library code raises these; only :mod:`cosim.cli.main` turns them into the process's exit code
(see the contract): each class carries its code, and the codes are defined here once.
"""

from __future__ import annotations

#: Success.
EXIT_OK = 0
#: An internal failure (a bug, a broken model, a run that failed mid-flight).
EXIT_INTERNAL = 1
#: Bad input: an unreadable or invalid scenario, a bad flag.
EXIT_INPUT = 2
#: No plan: infeasible, no path, a solver limit.
EXIT_NO_PLAN = 3
#: Interrupted by Ctrl-C or SIGTERM (128 + SIGINT, as shells report it).
EXIT_INTERRUPTED = 130


class CosimError(Exception):
    """Base of every error cosim raises on purpose."""

    exit_code = EXIT_INTERNAL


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

    exit_code = EXIT_INPUT

    def __init__(self, source: str, field: str, message: str) -> None:
        self.source = str(source)
        self.field = field
        self.message = message
        super().__init__(f"{self.source}: {field}: {message}" if field else f"{self.source}: {message}")


class ScenarioError(InputError):
    """A scenario file that cannot be read or does not validate."""


class NoPlanError(CosimError):
    """A planner found no plan: infeasible, no path, or a solver limit. Exit code 3."""

    exit_code = EXIT_NO_PLAN


class FlightError(CosimError):
    """The flight layer could not be set up (e.g. a broken aircraft model). Exit code 1."""


class RecordError(CosimError):
    """A log could not be written or read."""


class LogExistsError(RecordError):
    """The log file to create exists already (a log is never overwritten)."""


class NotBuiltError(CosimError):
    """A subcommand whose engine has not landed yet. Exit code 1, never made-up results."""


class RunInterrupted(CosimError):
    """A run stopped by Ctrl-C or SIGTERM; its log was finished. Exit code 130."""

    exit_code = EXIT_INTERRUPTED


class RunFailed(CosimError):
    """A run that failed mid-flight, or in which every UAV diverged; its log was finished
    with what it had. Exit code 1."""
