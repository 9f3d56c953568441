"""Load and validate scenario YAML files (the contract's "Scenario YAML").

Every problem raises :class:`cosim.errors.ScenarioError` naming the file and the field,
e.g. ``scenarios/x.yaml: uavs[1].position: inside no-fly zone nfz1``.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import types
import typing
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import yaml
from shapely.geometry import Polygon
from shapely.validation import explain_validity

from cosim.errors import ScenarioError
from cosim.scenario import strict_yaml
from cosim.scenario.aircraft_path import find_aircraft, missing_aircraft_message
from cosim.scenario.catalogue import THREAT_TYPES
from cosim.scenario.limits import MAX_ALTITUDE_M, MAX_COUNTS, MAX_WIND_MPS, id_problem, safe_component
from cosim.scenario.model import (
    Battlefield,
    CircleZone,
    CombinedOptions,
    DecoupledOptions,
    MissionOptions,
    Origin,
    PlannerOptions,
    PolygonZone,
    Scenario,
    Target,
    Threat,
    Uav,
    Zone,
)
from cosim.scenario.overrides import Override, Written, apply_overrides, as_overrides, attribute
from cosim.scenario.wind import TURBULENCE_LEVELS, Gust, Wind, gust_overlap_text, overlapping_gust

_TOP_KEYS = {
    "name", "description", "battlefield", "origin", "altitude_m", "aircraft", "uavs",
    "targets", "nfz", "threats", "planner", "base", "mission", "wind",
}
_REQUIRED_TOP = ("battlefield", "altitude_m", "aircraft", "uavs", "targets")

#: Choices of string-valued planner options.
_CHOICES = {
    "formulation": ("thesis", "improved"),
    "allocation": ("one-per-uav", "multi"),
    "objective": ("min-sum", "min-max"),
    "roadmap": ("voronoi", "visibility"),
    "threats_fire": ("once", "always"),
    "replan_planner": ("decoupled", "combined"),
    "after": ("stop", "loiter", "return"),
    "state": ("unclassified", "classified"),
}
_PROBABILITIES = ("p_misidentify", "p_survive_attack")


class _Checker:
    """Validation helpers bound to one file, so every error names it."""

    def __init__(self, source: str) -> None:
        self.source = source
        #: What ``--set`` overrides wrote: their fields' errors name the override, not the file.
        self.written: tuple[Written, ...] = ()

    def fail(self, field: str, message: str) -> typing.NoReturn:
        raise attribute(ScenarioError(self.source, field, message), self.written)

    def keys(self, obj: Any, field: str, allowed: set[str], required: tuple[str, ...] = ()) -> dict:
        if not isinstance(obj, dict):
            self.fail(field, f"must be a mapping, got {_kind(obj)}")
        for k in obj:
            if not isinstance(k, str):
                self.fail(field, f"key {k!r} is not a string")
            if k not in allowed:
                hint = difflib.get_close_matches(k, sorted(allowed), n=1)
                sub = f"{field}.{k}" if field else k
                self.fail(sub, "unknown key" + (f" (did you mean '{hint[0]}'?)" if hint else
                                                f"; expected one of: {', '.join(sorted(allowed))}"))
        for k in required:
            if k not in obj:
                self.fail(f"{field}.{k}" if field else k, "missing required key")
        return obj

    def number(self, v: Any, field: str, *, positive: bool = False, nonneg: bool = False,
               lo: float | None = None, hi: float | None = None) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            self.fail(field, f"must be a number, got {_kind(v)}")
        x = float(v)
        if not math.isfinite(x):
            self.fail(field, f"must be finite, got {v}")
        if positive and x <= 0:
            self.fail(field, f"must be positive, got {_fmt(x)}")
        if nonneg and x < 0:
            self.fail(field, f"must not be negative, got {_fmt(x)}")
        if lo is not None and x < lo:
            self.fail(field, f"must be at least {_fmt(lo)}, got {_fmt(x)}")
        if hi is not None and x > hi:
            self.fail(field, f"must be at most {_fmt(hi)}, got {_fmt(x)}")
        return x

    def integer(self, v: Any, field: str, *, lo: int | None = None) -> int:
        if isinstance(v, bool) or not isinstance(v, int):
            self.fail(field, f"must be an integer, got {_kind(v)}")
        if lo is not None and v < lo:
            self.fail(field, f"must be at least {lo}, got {v}")
        return int(v)

    def string(self, v: Any, field: str) -> str:
        if not isinstance(v, str) or not v.strip():
            self.fail(field, f"must be a non-empty string, got {_kind(v)}")
        return v

    def boolean(self, v: Any, field: str) -> bool:
        if not isinstance(v, bool):
            self.fail(field, f"must be true or false, got {_kind(v)}")
        return v

    def vec(self, v: Any, field: str, n: int = 2) -> tuple[float, ...]:
        if not isinstance(v, (list, tuple)):
            self.fail(field, f"must be a list of {n} numbers, got {_kind(v)}")
        if len(v) != n:
            self.fail(field, f"must have {n} numbers, got {len(v)}")
        return tuple(self.number(x, f"{field}[{i}]") for i, x in enumerate(v))

    def xy(self, v: Any, field: str) -> tuple[float, float]:
        """A point or a vector: two numbers, x east and y north."""
        x, y = self.vec(v, field, 2)
        return x, y

    def items(self, v: Any, field: str, *, allow_empty: bool, limit: str = "") -> list:
        """A list, at most ``MAX_COUNTS[limit]`` long (``limit`` defaults to ``field``)."""
        if v is None and allow_empty:
            return []
        if not isinstance(v, list):
            self.fail(field, f"must be a list, got {_kind(v)}")
        if not v and not allow_empty:
            self.fail(field, "must not be empty")
        most = MAX_COUNTS.get(limit or field)
        if most is not None and len(v) > most:
            self.fail(field, f"has {len(v)} entries; at most {most} are allowed")
        return v

    def ident(self, v: Any, field: str) -> str:
        """An id or a name: see :data:`cosim.scenario.limits.ID_RULE`."""
        if isinstance(v, bool) or not isinstance(v, (str, int)):
            self.fail(field, f"must be a string, got {_kind(v)}")
        text = str(v)
        problem = id_problem(text)
        if problem is not None:
            self.fail(field, problem)
        return text


def _kind(v: Any) -> str:
    if v is None:
        return "nothing"
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, dict):
        return "a mapping"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, str):
        return f"the string {v!r}"
    return f"{type(v).__name__} {v!r}"


def _fmt(x: float) -> str:
    return f"{x:g}"


def load_scenario(path: str | Path, overrides: Sequence[Override | str] = ()) -> Scenario:
    """Read, validate and return the scenario in ``path``, with ``overrides`` (``--set
    KEY=VALUE``, see :mod:`cosim.scenario.overrides`) applied before validation.

    Raises
    ------
    ScenarioError
        The file cannot be read, is not YAML, or any field is invalid.
    """
    return load_scenario_and_text(path, overrides)[0]


def load_scenario_and_text(path: str | Path, overrides: Sequence[Override | str] = ()) -> tuple[Scenario, str]:
    """:func:`load_scenario`, and the text it read: the file is read once, so a pipe
    (``/dev/stdin``, ``<(...)``) gives its scenario to a log as well as to the run."""
    p = Path(path)
    source = str(path)
    try:
        # Refused before reading: a huge file would take minutes and gigabytes to parse.
        if p.is_file() and (big := strict_yaml.too_large(p.stat().st_size)):
            raise ScenarioError(source, "", big)
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(source, "", "no such file") from None
    except IsADirectoryError:
        raise ScenarioError(source, "", "is a directory, not a scenario file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(source, "", f"cannot be read ({exc.__class__.__name__})") from None
    return parse_scenario(text, source=source, default_name=safe_component(p.stem),
                          base_dir=p.resolve().parent,
                          file_path=p.resolve(), overrides=overrides), text


def parse_scenario(text: str, *, source: str = "<scenario>", default_name: str = "scenario",
                   base_dir: Path | None = None, file_path: Path | None = None,
                   overrides: Sequence[Override | str] = ()) -> Scenario:
    """Validate scenario YAML text; see :func:`load_scenario`."""
    c = _Checker(source)
    data = _document(c, text)
    if overrides:
        data, c.written = apply_overrides(data, as_overrides(overrides))
    c.keys(data, "", _TOP_KEYS, _REQUIRED_TOP)

    name = c.ident(data["name"], "name") if "name" in data else safe_component(default_name)
    description = ""
    if "description" in data:
        if not isinstance(data["description"], str):
            c.fail("description", f"must be a string, got {_kind(data['description'])}")
        description = data["description"]

    bx = c.vec(data["battlefield"], "battlefield", 4)
    if bx[2] <= bx[0] or bx[3] <= bx[1]:
        c.fail("battlefield", "must be [xmin, ymin, xmax, ymax] with xmax > xmin and ymax > ymin")
    field_ = Battlefield(*bx)
    origin = _origin(c, data["origin"]) if "origin" in data else Origin()

    altitude_m = c.number(data["altitude_m"], "altitude_m", positive=True, hi=MAX_ALTITUDE_M)
    aircraft = c.string(data["aircraft"], "aircraft")
    aircraft_dir = find_aircraft(aircraft, base_dir)
    if aircraft_dir is None:
        c.fail("aircraft", missing_aircraft_message(aircraft, base_dir))

    nfz = tuple(_zone(c, z, f"nfz[{i}]") for i, z in enumerate(c.items(data.get("nfz"), "nfz", allow_empty=True)))
    threats = tuple(_threat(c, t, f"threats[{i}]")
                    for i, t in enumerate(c.items(data.get("threats"), "threats", allow_empty=True)))
    uavs = tuple(_uav(c, u, f"uavs[{i}]") for i, u in enumerate(c.items(data["uavs"], "uavs", allow_empty=False)))
    targets = tuple(_target(c, t, f"targets[{i}]")
                    for i, t in enumerate(c.items(data["targets"], "targets", allow_empty=False)))
    _check_unique(c, {"nfz": nfz, "threats": threats, "uavs": uavs, "targets": targets})
    _check_places(c, field_, nfz, {"uavs": uavs, "targets": targets})
    base = _base(c, data["base"], field_, nfz) if "base" in data else None

    planner = _planner(c, data.get("planner"))
    mission = _options(c, data.get("mission"), "mission", MissionOptions)
    wind = _wind(c, data["wind"]) if data.get("wind") is not None else None
    return Scenario(
        name=name, description=description, battlefield=field_, origin=origin,
        altitude_m=altitude_m, aircraft=aircraft, uavs=uavs, targets=targets, nfz=nfz,
        threats=threats, planner=planner, mission=mission, wind=wind, base_m=base, source=file_path,
        aircraft_dir=aircraft_dir,
    )


def _document(c: _Checker, text: str) -> dict:
    """The file's top-level mapping, parsed strictly (no duplicate key, bounded size)."""
    if big := strict_yaml.too_large(len(text.encode("utf-8", "surrogatepass"))):
        c.fail("", big)
    if not text.strip():
        c.fail("", "the file is empty")
    try:
        data = strict_yaml.load(text)
    except strict_yaml.DuplicateKeyError as exc:
        key = exc.key if id_problem(exc.key) is None else ascii(exc.key)[:80]
        c.fail(key, f"duplicate key (lines {exc.first_line} and {exc.second_line}); "
                    "a key may appear once in a mapping")
    except yaml.YAMLError as exc:
        c.fail("", strict_yaml.problem(exc))
    if data is None:
        c.fail("", "the file is empty")
    if not isinstance(data, dict):
        c.fail("", f"must be a mapping of scenario keys, got {_kind(data)}")
    return data


def _origin(c: _Checker, d: Any) -> Origin:
    o = c.keys(d, "origin", {"lat_deg", "lon_deg", "ground_m"}, ("lat_deg", "lon_deg"))
    return Origin(
        lat_deg=c.number(o["lat_deg"], "origin.lat_deg", lo=-89.0, hi=89.0),
        lon_deg=c.number(o["lon_deg"], "origin.lon_deg", lo=-180.0, hi=180.0),
        ground_m=c.number(o.get("ground_m", 0.0), "origin.ground_m", lo=-500.0, hi=9000.0),
    )


def _check_unique(c: _Checker, groups: dict[str, tuple]) -> None:
    """Ids are unique across every group (they name topics, frames and events)."""
    seen: dict[str, str] = {}
    for group, objs in groups.items():
        for i, o in enumerate(objs):
            if o.id in seen:
                c.fail(f"{group}[{i}].id", f"duplicate id '{o.id}' (already used in {seen[o.id]})")
            seen[o.id] = f"{group}[{i}]"


def _check_places(c: _Checker, field_: Battlefield, nfz: tuple[Zone, ...], groups: dict[str, tuple]) -> None:
    """UAVs and targets start on the battlefield, outside every zone there from the start."""
    for group, objs in groups.items():
        for i, o in enumerate(objs):
            if not field_.contains(o.position_m):
                c.fail(f"{group}[{i}].position", "outside the battlefield")
            for z in nfz:
                if z.appears_s == 0.0 and z.signed_distance_m(o.position_m) <= 0.0:
                    c.fail(f"{group}[{i}].position", f"inside no-fly zone {z.id}")


def _base(c: _Checker, v: Any, field_: Battlefield, nfz: tuple[Zone, ...]) -> tuple[float, float]:
    base = c.xy(v, "base")
    if not field_.contains(base):
        c.fail("base", "outside the battlefield")
    for z in nfz:
        if z.signed_distance_m(base) <= 0.0:
            c.fail("base", f"inside no-fly zone {z.id}")
    return base


def _id(c: _Checker, d: dict, field: str) -> str:
    return c.ident(d["id"], f"{field}.id")


def _appears(c: _Checker, d: dict, field: str) -> float:
    return c.number(d.get("appears_s", 0.0), f"{field}.appears_s", nonneg=True)


def _uav(c: _Checker, d: Any, field: str) -> Uav:
    c.keys(d, field, {"id", "position", "velocity"}, ("id", "position", "velocity"))
    vel = c.xy(d["velocity"], f"{field}.velocity")
    if math.hypot(*vel) <= 0.0:
        c.fail(f"{field}.velocity", "initial speed must not be zero (a fixed-wing UAV cannot hover)")
    return Uav(_id(c, d, field), c.xy(d["position"], f"{field}.position"), vel)


def _target(c: _Checker, d: Any, field: str) -> Target:
    c.keys(d, field, {"id", "position", "value", "appears_s", "state"}, ("id", "position"))
    state = "unclassified"
    if "state" in d:
        state = c.string(d["state"], f"{field}.state")
        if state not in _CHOICES["state"]:
            c.fail(f"{field}.state", f"must be one of {', '.join(_CHOICES['state'])}, got '{state}'")
    return Target(
        _id(c, d, field), c.xy(d["position"], f"{field}.position"),
        value=c.number(d.get("value", 100.0), f"{field}.value", nonneg=True),
        appears_s=_appears(c, d, field), state=state,
    )


def _zone(c: _Checker, d: Any, field: str) -> Zone:
    c.keys(d, field, {"id", "center", "radius_m", "polygon", "appears_s"}, ("id",))
    zid = _id(c, d, field)
    if "polygon" in d:
        if "center" in d or "radius_m" in d:
            c.fail(field, "give either center and radius_m (a circle) or polygon, not both")
        raw = c.items(d["polygon"], f"{field}.polygon", allow_empty=False, limit="polygon")
        verts = tuple(c.xy(v, f"{field}.polygon[{i}]") for i, v in enumerate(raw))
        if len(verts) < 3:
            c.fail(f"{field}.polygon", f"needs at least 3 vertices, got {len(verts)}")
        poly = Polygon(verts)
        if poly.convex_hull.area <= 1e-9 or len(set(verts)) < 3:
            c.fail(f"{field}.polygon", "is degenerate (zero area)")
        if not poly.is_valid or poly.area <= 1e-9:
            why = explain_validity(poly).split("[")[0].strip().lower()
            c.fail(f"{field}.polygon", f"is not a simple polygon ({why})")
        return PolygonZone(zid, verts, appears_s=_appears(c, d, field))
    if "center" not in d or "radius_m" not in d:
        missing = "center" if "center" not in d else "radius_m"
        c.fail(f"{field}.{missing}", "missing required key (a zone is center + radius_m, or polygon)")
    return CircleZone(zid, c.xy(d["center"], f"{field}.center"),
                      c.number(d["radius_m"], f"{field}.radius_m", positive=True),
                      appears_s=_appears(c, d, field))


def _threat(c: _Checker, d: Any, field: str) -> Threat:
    c.keys(d, field, {"id", "position", "range_m", "pok", "type", "appears_s"}, ("id", "position"))
    ttype = None
    range_m = pok = None
    if "type" in d:
        ttype = c.string(d["type"], f"{field}.type")
        if ttype not in THREAT_TYPES:
            hint = difflib.get_close_matches(ttype, list(THREAT_TYPES), n=1)
            c.fail(f"{field}.type", f"unknown threat type '{ttype}'"
                   + (f" (did you mean '{hint[0]}'?)" if hint else f"; known: {', '.join(THREAT_TYPES)}"))
        range_m, pok = THREAT_TYPES[ttype].range_m, THREAT_TYPES[ttype].pok
    if "range_m" in d:
        range_m = c.number(d["range_m"], f"{field}.range_m", positive=True)
    if "pok" in d:
        pok = c.number(d["pok"], f"{field}.pok", lo=0.0, hi=1.0)
    if range_m is None:
        c.fail(f"{field}.range_m", "missing (give range_m, or a catalogue type)")
    if pok is None:
        c.fail(f"{field}.pok", "missing (give pok, or a catalogue type)")
    return Threat(_id(c, d, field), c.xy(d["position"], f"{field}.position"), range_m, pok,
                  type=ttype, appears_s=_appears(c, d, field))


def _gusts(c: _Checker, v: Any) -> tuple[Gust, ...]:
    gusts: list[Gust] = []
    for i, d in enumerate(c.items(v, "wind.gusts", allow_empty=True)):
        f = f"wind.gusts[{i}]"
        c.keys(d, f, {"start_s", "east_mps", "north_mps", "down_mps", "rise_s", "hold_s", "fall_s"},
               ("start_s",))
        speeds = {k: c.number(d.get(k, 0.0), f"{f}.{k}", lo=-MAX_WIND_MPS, hi=MAX_WIND_MPS)
                  for k in ("east_mps", "north_mps", "down_mps")}
        g = Gust(start_s=c.number(d["start_s"], f"{f}.start_s", nonneg=True), **speeds,
                     rise_s=c.number(d.get("rise_s", 1.0), f"{f}.rise_s", positive=True),
                     hold_s=c.number(d.get("hold_s", 1.0), f"{f}.hold_s", nonneg=True),
                     fall_s=c.number(d.get("fall_s", 1.0), f"{f}.fall_s", positive=True))
        gusts.append(g)
        if overlapping_gust(gusts) == i:
            c.fail(f"{f}.start_s", gust_overlap_text(gusts, i))
    return tuple(gusts)


def _wind(c: _Checker, d: Any) -> Wind:
    c.keys(d, "wind", {"east_mps", "north_mps", "down_mps", "turbulence", "gusts"})
    turbulence = None
    if d.get("turbulence") is not None:
        turbulence = c.string(d["turbulence"], "wind.turbulence")
        if turbulence not in TURBULENCE_LEVELS:
            c.fail("wind.turbulence", f"must be one of {', '.join(TURBULENCE_LEVELS)}, got '{turbulence}'")
    east, north, down = (c.number(d.get(k, 0.0), f"wind.{k}", lo=-MAX_WIND_MPS, hi=MAX_WIND_MPS)
                         for k in ("east_mps", "north_mps", "down_mps"))
    return Wind(east_mps=east, north_mps=north, down_mps=down, turbulence=turbulence,
                gusts=_gusts(c, d.get("gusts")))


def _planner(c: _Checker, d: Any) -> PlannerOptions:
    if d is None:
        return PlannerOptions()
    c.keys(d, "planner", {"decoupled", "combined"})
    return PlannerOptions(
        decoupled=_options(c, d.get("decoupled"), "planner.decoupled", DecoupledOptions),
        combined=_options(c, d.get("combined"), "planner.combined", CombinedOptions),
    )


def _options(c: _Checker, d: Any, field: str, cls: type) -> Any:
    """Fill an options dataclass from a mapping, checking each value against its type hint.

    The allowed keys are the dataclass's fields, so a new option needs only a new field.
    """
    if d is None:
        return cls()
    fields = {f.name: f for f in dataclasses.fields(cls)}
    c.keys(d, field, set(fields))
    hints = typing.get_type_hints(cls)
    values = {k: _typed(c, v, f"{field}.{k}", hints[k], k) for k, v in d.items()}
    return cls(**values)


def _typed(c: _Checker, v: Any, field: str, hint: Any, key: str) -> Any:
    optional = False
    if isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union:
        args = [a for a in typing.get_args(hint) if a is not type(None)]
        optional = len(args) < len(typing.get_args(hint))
        hint = args[0]
    if v is None and optional:
        return None
    checks: dict[Any, Callable[[Any, str], Any]] = {
        bool: c.boolean,
        int: lambda x, f: c.integer(x, f, lo=1),
        float: lambda x, f: c.number(x, f, nonneg=True),
        str: c.string,
    }
    out = checks[hint](v, field)
    if hint is float and key.endswith(("_m", "_s", "_kg", "_mps", "_n")) and key != "vmin_mps" and out <= 0:
        c.fail(field, f"must be positive, got {_fmt(out)}")
    if key == "inflate" and out < 1.0:
        c.fail(field, f"must be at least 1, got {_fmt(out)}")
    if key in _PROBABILITIES and out > 1.0:
        c.fail(field, f"must be at most 1, got {_fmt(out)}")
    if key in _CHOICES and out not in _CHOICES[key]:
        c.fail(field, f"must be one of {', '.join(_CHOICES[key])}, got '{out}'")
    if key == "polygon_sides" and out < 3:
        c.fail(field, f"must be at least 3, got {out}")
    return out


__all__ = ["load_scenario", "load_scenario_and_text", "parse_scenario"]


def override_options(options: Any, overrides: Mapping[str, Any], *, field: str, source: str) -> Any:
    """A copy of an options record with ``overrides`` applied, each checked as in a scenario file.

    Raises
    ------
    ScenarioError
        An unknown key (the message lists the known ones) or a bad value.
    """
    merged = {**dataclasses.asdict(options), **overrides}
    return _options(_Checker(source), merged, field, type(options))
