"""Guidance bench: the followers flown in JSBSim beside the floor the roll dynamics allow.

Cases (mav85 at 13.41 m/s, no wind, guidance at 40 Hz): single fillets of 30, 90 and 180 deg
at 6.5 m, a square and a figure eight filleted at 6.5 m. Each row gives a follower's peak
cross-track after capture (:mod:`cosim.sim.capture`) and the *floor*: the peak error of an
ideal follower limited only by the roll dynamics. That follower knows the path in advance and
commands the best trapezoid of bank (rolled in and out at the autopilot's bank-rate limit,
through the roll loop's first-order lag, in a coordinated turn), chosen by Nelder-Mead to
make its peak error smallest; for the square and the eight, the worst of their corners'. The
target: L1 peak at most 0.3 m, or at most 1.5 times the floor, on every fillet.
"""

from __future__ import annotations

import math
from pathlib import Path as FsPath
from typing import Any

import numpy as np
import shapely
from scipy.optimize import brentq, minimize

from cosim.flight.autopilot import load_gains
from cosim.flight.course_loop import G_MPS2, CourseLoop
from cosim.flight.envelope import load_envelope
from cosim.flight.guidance import PathFollower, make_law
from cosim.flight.guidance_design import roll_lag_s
from cosim.flight.guidance_gains import load_l1_gains
from cosim.flight.path_manager import manage, managed_path
from cosim.flight.vehicle import Vehicle
from cosim.planners.path import Path
from cosim.scenario.aircraft_path import find_aircraft
from cosim.scenario.model import Origin
from cosim.sim.capture import errors_along, phases

AIRCRAFT = "mav85"
SPEED_MPS = 13.41
RADIUS_M = 6.5
GUIDANCE_HZ = 40.0
FILLETS_DEG = (30.0, 90.0, 180.0)
#: Target of the L1 follower on the fillets: peak after capture, m, or this times the floor.
MAX_PEAK_M = 0.3
MAX_FLOOR_RATIO = 1.5
_LEG_M = 25.0


def _folder() -> FsPath:
    folder = find_aircraft(AIRCRAFT)
    if folder is None:
        raise FileNotFoundError(f"aircraft {AIRCRAFT} not found")
    return folder


def fillet_path(turn_deg: float, radius_m: float = RADIUS_M, exit_m: float = _LEG_M) -> Path:
    """A leg east, a right turn of ``turn_deg`` filleted at ``radius_m``, a leg of ``exit_m``
    on."""
    c = math.radians(90.0 + turn_deg)  # course of the second leg, clockwise from north
    corner = (_LEG_M, 0.0)
    if turn_deg >= 179.0:
        # A reversal has no corner to fillet: a half circle between two parallel legs.
        pts = [(0.0, 0.0), corner, (corner[0], -2 * radius_m),
               (corner[0] - exit_m, -2 * radius_m)]
        return _filleted(Path.polyline(pts), radius_m)
    end = (corner[0] + exit_m * math.sin(c), corner[1] + exit_m * math.cos(c))
    return _filleted(Path.polyline([(0.0, 0.0), corner, end]), radius_m)


def _filleted(path: Path, radius_m: float) -> Path:
    segments, _ = manage(path, radius_m)
    return managed_path(segments)


def closed_paths(radius_m: float = RADIUS_M) -> dict[str, tuple[Path, tuple[float, ...]]]:
    """The square and the figure eight, filleted, with their corners' turns (deg)."""
    square = Path.polyline([(0, 0), (40, 0), (40, 40), (0, 40), (0, 0), (40, 0)])
    eight = Path.polyline([(0, 0), (40, 0), (0, 40), (40, 40), (0, 0), (40, 0)])
    return {"square": (_filleted(square, radius_m), (90.0,)),
            "figure eight": (_filleted(eight, radius_m), (135.0,))}


def fly(path: Path, guidance: str, aircraft_dir: FsPath | None = None, t_max_s: float = 40.0
        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fly ``path`` from its start on its course; samples (t, xy, course) at the guidance
    rate until the follower is done."""
    folder = aircraft_dir or _folder()
    start = path.start_m
    p1 = path.point_at(0.1)
    course0 = math.atan2(p1[0] - start[0], p1[1] - start[1])
    v = Vehicle(folder, origin=Origin(39.65, -79.95, 300.0), position_m=start,
                altitude_m=50.0, course_rad=course0, airspeed_mps=SPEED_MPS)
    try:
        env, g = v.envelope, v.gains
        loop = CourseLoop(g.course_kp, g.course_ki, env.bank_limit_rad, g.bank_rate_rps)
        law = make_law(guidance, loop, RADIUS_M, load_l1_gains(folder))
        f = PathFollower(path, law=law, airspeed_mps=SPEED_MPS, turn_radius_m=RADIUS_M,
                         loop=loop)
        n = max(1, round(1.0 / (v.dt_s * GUIDANCE_HZ)))
        rows = []
        while True:
            st = v.state()
            rows.append((st.t_s, st.x_m, st.y_m, st.course_rad))
            cmd = f.update(st.t_s, st.x_m, st.y_m, st.course_rad, st.groundspeed_mps)
            if cmd.done or st.t_s > t_max_s:
                break
            v.step(cmd.course_cmd_rad, cmd.airspeed_cmd_mps, 50.0, n=n)
    finally:
        v.close()
    a = np.asarray(rows)
    return a[:, 0], a[:, 1:3], a[:, 3]


def peak_after_capture(path: Path, guidance: str) -> tuple[float | None, float | None]:
    """(capture time s, peak cross-track after capture m) of one flight."""
    t, xy, course = fly(path, guidance)
    xt, ce = errors_along(t, xy, course, [(0.0, path)])
    ph = phases(t, xt, ce)
    return ph.capture_s, ph.xtrack_track_max_m


def roll_floor_m(turn_deg: float, *, speed_mps: float, radius_m: float, bank_limit_rad: float,
                 bank_rate_rps: float, lag_s: float, dt_s: float = 1.0 / 120.0) -> float:
    """Peak cross-track of the ideal follower through one fillet (see the module), m.

    Its bank command rolls in at the rate limit to a bank ``b`` from ``t1`` before the arc
    and out again at a time chosen so that it ends on the exit course exactly (a straight
    line on after that, so the error can only shrink); ``t1`` and ``b`` minimise the peak.
    """
    # A long exit leg: the ideal's track is compared with the path, not with its end point.
    path = fillet_path(turn_deg, radius_m, exit_m=100.0)
    line = path.linestring()
    turn = math.radians(turn_deg)
    t_arc = path.segments[0].length_m / speed_mps  # time to the arc's start
    bank_arc = math.atan(speed_mps ** 2 / (G_MPS2 * radius_m))
    sim = {"v": speed_mps, "p": bank_rate_rps, "tau": lag_s, "dt": dt_s}

    def peak(x: np.ndarray) -> float:
        t_in = t_arc - float(x[0])
        b = float(np.clip(x[1], 0.05, bank_limit_rad))
        settle_s = 2.0 * b / bank_rate_rps + 10.0 * lag_s + 0.5

        def short_of_turn(hold_s: float) -> float:
            return turn - _kinematic(t_in, t_in + hold_s, b, horizon_s=t_in + hold_s + settle_s,
                                     **sim)[1]

        # Held long enough the bank turns any angle: 2 pi at the gentlest bank tried.
        hi = 2.0 * math.pi * speed_mps / (G_MPS2 * math.tan(b)) + 1.0
        hold = brentq(short_of_turn, 0.0, hi, xtol=1e-5) if short_of_turn(0.0) > 0 else 0.0
        xy, _ = _kinematic(t_in, t_in + hold, b, horizon_s=t_in + hold + settle_s, **sim)
        return float(shapely.distance(line, shapely.points(xy)).max())

    # The peak is not smooth in (t1, b): start the simplex at the best of a coarse grid.
    grid = [(t, b) for t in np.linspace(0.0, 0.5, 11)
            for b in np.linspace(min(0.5 * bank_arc, bank_arc - 0.15), bank_limit_rad, 12)]
    t1, b0 = min(grid, key=lambda x: peak(np.asarray(x)))
    simplex = np.array([[t1, b0], [t1 + 0.03, b0], [t1, b0 - 0.05]])
    best = minimize(peak, simplex[0], method="Nelder-Mead",
                    options={"initial_simplex": simplex, "xatol": 1e-3, "fatol": 1e-4,
                             "maxiter": 200})
    return float(best.fun)


def _kinematic(t_in_s: float, t_out_s: float, bank_rad: float, *, v: float, p: float,
               tau: float, dt: float, horizon_s: float) -> tuple[np.ndarray, float]:
    """Positions of a coordinated turn whose bank command ramps to ``bank_rad`` (right) from
    ``t_in_s`` and back to 0 from ``t_out_s`` at rate ``p``, through a lag ``tau``; and the
    course turned by the end, rad."""
    n = int(horizon_s / dt)
    x, y, chi, phi, cmd = 0.0, 0.0, 0.0, 0.0, 0.0
    out = np.empty((n, 2))
    for k in range(n):
        t = k * dt
        target = bank_rad if t_in_s <= t < max(t_out_s, t_in_s) else 0.0
        cmd += max(-p * dt, min(p * dt, target - cmd))
        phi += (cmd - phi) * dt / tau
        chi += G_MPS2 * math.tan(phi) / v * dt
        # Start heading east along the first leg (course pi/2).
        x += v * math.cos(chi) * dt
        y -= v * math.sin(chi) * dt
        out[k] = (x, y)
    return out, chi


def run(quick: bool = False) -> dict[str, Any]:
    """Peak error after capture of each follower beside the roll floor, per case."""
    folder = _folder()
    g, env = load_gains(folder), load_envelope(folder)
    floor_kw = {"speed_mps": SPEED_MPS, "radius_m": RADIUS_M,
                "bank_limit_rad": env.bank_limit_rad, "bank_rate_rps": g.bank_rate_rps,
                "lag_s": roll_lag_s(folder)}
    floors = {d: roll_floor_m(d, **floor_kw) for d in set(FILLETS_DEG) | {90.0, 135.0}}
    cases: dict[str, tuple[Path, tuple[float, ...]]] = {
        f"fillet {d:g} deg": (fillet_path(d), (d,)) for d in FILLETS_DEG}
    if not quick:
        cases.update(closed_paths())
    laws = ("l1",) if quick else ("l1", "vector-field")
    rows, fillet_ok = [], True
    for name, (path, turns) in cases.items():
        floor = max(floors[d] for d in turns)
        row: dict[str, Any] = {"case": name, "floor_m": round(floor, 3)}
        for law in laws:
            _, peak = peak_after_capture(path, law)
            row[f"{law}_peak_m"] = None if peak is None else round(peak, 3)
        rows.append(row)
        if name.startswith("fillet"):
            peak = row["l1_peak_m"]
            fillet_ok &= peak is not None and (peak <= MAX_PEAK_M
                                               or peak <= MAX_FLOOR_RATIO * floor)
    worst = max((r["l1_peak_m"] or math.inf) / r["floor_m"] for r in rows
                if r["case"].startswith("fillet"))
    return {"name": "guidance (peak cross-track after capture vs roll floor)", "rows": rows,
            "targets": [{"what": f"L1 fillet peak <= {MAX_PEAK_M} m or <= {MAX_FLOOR_RATIO} x "
                                 f"floor (worst peak/floor shown)", "value": worst,
                         "limit": MAX_FLOOR_RATIO, "ok": fillet_ok}]}
