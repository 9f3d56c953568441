"""The documented limits of every input: file size, counts, ids, rates, wind, altitude, speed.

One place for the numbers the README's "Limits" list gives; the scenario loader, the run
layer and the command line check against them. They are bounds of what cosim is built and
tested for, not of the thesis: a value outside is refused with a one-line error naming the
field, never clipped.
"""

from __future__ import annotations

import re

#: Largest scenario file read, bytes (10 MiB): the thesis's scenarios are under 2 kB, and a
#: 1000-UAV, 1000-target file is about 100 kB; beyond this YAML parsing takes minutes.
MAX_FILE_BYTES = 10 * 1024 * 1024

#: Largest number of each list in a scenario (and of vertices of one polygon, of gusts).
MAX_COUNTS = {"uavs": 1000, "targets": 1000, "nfz": 1000, "threats": 1000,
              "polygon": 1000, "wind.gusts": 1000}

#: Longest id or scenario name, characters.
MAX_ID_CHARS = 64
#: Ids and names: letters, digits, ``_``, ``.`` and ``-``, not starting with ``.`` or ``-``.
#: They become MCAP topic names, frame names and the log's file name, and are printed in
#: summaries, so they can hold no path separator, no space, no newline and no NUL.
ID_PATTERN = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]*")
_ID_CHAR = re.compile(r"[A-Za-z0-9_.\-]")
ID_RULE = (f"1-{MAX_ID_CHARS} characters from A-Z a-z 0-9 _ . -, "
           "not starting with '.' or '-'")

#: Highest constant flight altitude above ground, m. The aircraft folders give no altitude
#: bound; this is a physical one (ASSUMED, documented): small UAVs of the thesis's class fly
#: far below it, and their autopilots are designed near the ground (mav85 and zagi at 50 m
#: and 120 m): at 100 km the flight model diverges at once.
MAX_ALTITUDE_M = 5000.0

#: Largest wind or gust component, m/s (the scenario's ``wind`` and the ``--wind``/``--gust``
#: flags alike): beyond a hurricane's 60 m/s no small UAV flies.
MAX_WIND_MPS = 60.0

#: JSBSim step rate bounds, Hz: what is accepted, not what flies. The autopilots are designed
#: at the aircraft's own rate (mav85 120 Hz, zagi 100 Hz); far below it they are unstable
#: (measured: mav85 on s4 diverges at 20 Hz, flies at 25 Hz). Over 1000 Hz a run takes hours
#: for nothing.
MIN_RATE_HZ, MAX_RATE_HZ = 10.0, 1000.0

#: Longest simulated-time limit, s (a day of flight).
MAX_TIME_LIMIT_S = 86400.0


def id_problem(text: str) -> str | None:
    """What is wrong with ``text`` as an id or a scenario name, or ``None`` when it is fine."""
    if not text:
        return "must not be empty"
    if len(text) > MAX_ID_CHARS:
        return f"is {len(text)} characters long; an id is {ID_RULE}"
    bad = next((ch for ch in text if not _ID_CHAR.fullmatch(ch)), None)
    if bad is not None:
        return f"{ascii(text)[:80]} has the character {ascii(bad)}; an id is {ID_RULE}"
    if not ID_PATTERN.fullmatch(text):
        return f"{ascii(text)[:80]} starts with {text[0]!r}; an id is {ID_RULE}"
    return None


def safe_component(text: str, *, default: str = "scenario") -> str:
    """``text`` made into one safe file-name component (for log names from scenario names).

    Characters outside the id set become ``_``, leading dots and dashes are dropped and the
    length is bounded, so the result can never name a folder, a parent or an absolute path.
    """
    cleaned = "".join(ch if _ID_CHAR.fullmatch(ch) else "_" for ch in text)
    cleaned = cleaned.lstrip(".-")[:MAX_ID_CHARS]
    return cleaned or default


__all__ = ["ID_PATTERN", "ID_RULE", "MAX_ALTITUDE_M", "MAX_COUNTS", "MAX_FILE_BYTES", "MAX_ID_CHARS",
           "MAX_RATE_HZ", "MAX_TIME_LIMIT_S", "MAX_WIND_MPS", "MIN_RATE_HZ", "id_problem",
           "safe_component"]
