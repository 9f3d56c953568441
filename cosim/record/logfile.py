"""What every recorder does with its file and its status, apart from the messages."""

from __future__ import annotations

import math
import os
from pathlib import Path

from cosim.errors import LogExistsError, RecordError
from cosim.record import topics


def check_rate(pose_rate_hz: float) -> float:
    rate = float(pose_rate_hz)
    if not (math.isfinite(rate) and rate > 0.0):
        raise RecordError(f"pose_rate_hz must be a positive number, got {pose_rate_hz!r}")
    return rate


def check_status(status: str) -> None:
    if status not in topics.CLOSE_STATUSES:
        raise RecordError(f"close status must be one of {', '.join(topics.CLOSE_STATUSES)}, "
                          f"got {status!r}")


def create_exclusively(path: Path) -> None:
    """Create ``path`` empty, failing if it exists (``O_EXCL``): no two logs share a file."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    except FileExistsError:
        raise LogExistsError(f"{path}: exists; a log is never overwritten") from None
    except OSError as exc:
        raise RecordError(f"{path}: cannot create the log: {exc.strerror or exc}") from exc
    os.close(fd)


def exit_status(exc_type: type[BaseException] | None) -> str:
    if exc_type is None:
        return "complete"
    if issubclass(exc_type, (KeyboardInterrupt, SystemExit)):
        return "interrupted"  # Ctrl-C, or SIGTERM turned into KeyboardInterrupt by the CLI
    return "failed"
