"""The ``/map`` topic: the battlefield as ``foxglove.GeoJSON`` for the Map panel.

One FeatureCollection holds the whole world, as ``/scene`` does for the 3D panel: the
battlefield's outline, the no-fly zones, the threat ranges, the targets and the base, each
with ``properties`` the Map panel shows (``name``, ``kind``, ``state``) and a ``style``
(Leaflet path options: ``color``, ``weight``, ``opacity``, ``fillColor``, ``fillOpacity``).
It is re-sent whole with every ``/scene`` (at the start and on every pop-up or state
change), because Foxglove shows the latest message of a topic when seeking.

Coordinates are ``[longitude, latitude]`` in degrees (GeoJSON order), converted from the
local frame through :class:`cosim.geo.LocalFrame` (ECEF/ENU, good at km scale).
"""

from __future__ import annotations

import functools
from typing import Any, Iterable, Mapping, Sequence

from cosim.geo import LocalFrame
from cosim.record.scene import NEUTRAL, NFZ_EDGE, PENDING_ALPHA, RGBA, TARGET_COLORS, THREAT_COLORS
from cosim.record.topics import dumps
from cosim.scenario.model import Scenario, Threat, Zone

#: The base (home) marker's colour.
BASE_COLOR: RGBA = (0.10, 0.10, 0.10, 1.0)
FIELD_EDGE: RGBA = (0.35, 0.35, 0.35, 1.0)


def _hex(rgba: RGBA) -> str:
    r, g, b, _ = rgba
    return "#{:02x}{:02x}{:02x}".format(*(max(0, min(255, round(255 * c))) for c in (r, g, b)))


def _style(rgba: RGBA, *, fill_opacity: float, weight: float = 2.0, fade: float = 1.0) -> dict[str, Any]:
    return {"color": _hex(rgba), "weight": weight, "opacity": round(fade, 3),
            "fillColor": _hex(rgba), "fillOpacity": round(fill_opacity * fade, 3)}


def _feature(geometry: dict[str, Any], **properties: Any) -> dict[str, Any]:
    return {"type": "Feature", "geometry": geometry, "properties": properties}


def _lonlat(frame: LocalFrame, points: Iterable[Sequence[float]]) -> list[list[float]]:
    out = []
    for x, y in points:
        lat, lon, _ = frame.to_geodetic(float(x), float(y), 0.0)
        out.append([round(lon, 9), round(lat, 9)])  # 9 decimals: 0.1 mm
    return out


def _polygon(frame: LocalFrame, ring: Sequence[Sequence[float]]) -> dict[str, Any]:
    return {"type": "Polygon", "coordinates": [_lonlat(frame, ring)]}


class _Origin:
    """A local frame as a cache key: equal when its origin is (the conversion depends on
    nothing else)."""

    __slots__ = ("frame", "key")

    def __init__(self, frame: LocalFrame) -> None:
        self.frame = frame
        self.key = (frame.lat0, frame.lon0, frame.h0)

    def __hash__(self) -> int:
        return hash(self.key)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Origin) and self.key == other.key


@functools.lru_cache(maxsize=512)
def _outline(origin: _Origin, shape: Zone | Threat) -> tuple[tuple[float, float], ...]:
    """A zone's or threat range's outline in ``[lon, lat]``: converted once per run, not at
    every ``/map`` message (a mission re-sends the map at each state change: m1's 30 maps
    spent 4.8 ms each converting the same 7 outlines of 65-129 points)."""
    return tuple((lon, lat) for lon, lat in _lonlat(origin.frame, list(shape.geometry().exterior.coords)))


def _shape(frame: LocalFrame, shape: Zone | Threat) -> dict[str, Any]:
    return {"type": "Polygon", "coordinates": [[list(p) for p in _outline(_Origin(frame), shape)]]}


def _point(frame: LocalFrame, xy: Sequence[float]) -> dict[str, Any]:
    return {"type": "Point", "coordinates": _lonlat(frame, [xy])[0]}


def map_features(scenario: Scenario, frame: LocalFrame, t_s: float, *,
                 target_states: Mapping[str, str], threat_states: Mapping[str, str]) -> dict[str, Any]:
    """The world at ``t_s`` as a GeoJSON FeatureCollection (a JSON-ready dict).

    Parameters
    ----------
    scenario : Scenario
        The current world, pop-ups included.
    frame : LocalFrame
        The scenario's local frame (origin and ground height).
    t_s : float
        Simulated time, s: a zone, threat or target with ``appears_s > t_s`` is drawn faint.
    target_states, threat_states : mapping of str to str
        State per id, as :func:`cosim.record.scene.scene_update` takes them.
    """
    bf = scenario.battlefield
    corners = [(bf.xmin_m, bf.ymin_m), (bf.xmax_m, bf.ymin_m), (bf.xmax_m, bf.ymax_m),
               (bf.xmin_m, bf.ymax_m), (bf.xmin_m, bf.ymin_m)]
    features = [_feature(_polygon(frame, corners), name=scenario.name, kind="battlefield",
                         style=_style(FIELD_EDGE, fill_opacity=0.0, weight=1.0))]
    for z in scenario.nfz:
        fade = PENDING_ALPHA if z.appears_s > t_s else 1.0
        features.append(_feature(_shape(frame, z), name=z.id, kind="nfz",
                                 appears_s=z.appears_s, style=_style(NFZ_EDGE, fill_opacity=0.3, fade=fade)))
    for th in scenario.threats:
        state = threat_states.get(th.id, "inactive" if th.appears_s > t_s else "active")
        rgba = THREAT_COLORS.get(state, NEUTRAL)
        features.append(_feature(_shape(frame, th), name=th.id,
                                 kind="threat", state=state, pok=th.pok, range_m=th.range_m,
                                 style=_style(rgba, fill_opacity=rgba[3])))
    for tg in scenario.targets:
        state = target_states.get(tg.id, "popup-pending" if tg.appears_s > t_s else "unclassified")
        rgba = TARGET_COLORS.get(state, NEUTRAL)
        features.append(_feature(_point(frame, tg.position_m), name=tg.id, kind="target", state=state,
                                 value=tg.value, style=_style(rgba, fill_opacity=rgba[3])))
    if scenario.base_m is not None:
        features.append(_feature(_point(frame, scenario.base_m), name="base", kind="base",
                                 style=_style(BASE_COLOR, fill_opacity=1.0)))
    return {"type": "FeatureCollection", "features": features}


def map_geojson(scenario: Scenario, frame: LocalFrame, t_s: float, *,
                target_states: Mapping[str, str], threat_states: Mapping[str, str]) -> str:
    """:func:`map_features` as the compact JSON text ``foxglove.GeoJSON`` carries."""
    return dumps(map_features(scenario, frame, t_s, target_states=target_states, threat_states=threat_states))
