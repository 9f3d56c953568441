"""``cosim design`` and ``cosim envelope``: bad aircraft names are input errors."""

from __future__ import annotations

import pytest


@pytest.mark.parametrize("command", ["design", "envelope"])
def test_unknown_aircraft_exits_2(run_cli, command):
    code, out, err = run_cli(command, "no-such-plane")
    assert code == 2 and out == ""
    line = err.strip()
    assert "\n" not in line
    assert line.startswith("error: no-such-plane: aircraft: no aircraft folder 'no-such-plane' (looked in ")
    assert "COSIM_AIRCRAFT_PATH" in line


def test_resolve_aircraft_by_name_and_folder(repo_root):
    from cosim.scenario.aircraft_path import resolve_aircraft

    assert resolve_aircraft("mav85") == (repo_root / "aircraft" / "mav85").resolve()
    assert resolve_aircraft(str(repo_root / "aircraft" / "zagi")) == (repo_root / "aircraft" / "zagi").resolve()
    assert resolve_aircraft("../mav85") is None
