"""Write the Foxglove layout for cosim logs (``foxglove/cosim-layout.json``).

The layout is the JSON the Foxglove app exports and imports ("Layouts -> Import from
file..."): ``configById`` (panel id -> its settings; the id's prefix before ``!`` is the
panel type), ``layout`` (the split tree of panel ids) and the global settings. The plots
name UAV topics explicitly (Foxglove's message paths take one topic each), so the UAV ids are
a parameter::

    python foxglove/make_layout.py --out foxglove/cosim-layout.json   # the committed file
    python foxglove/make_layout.py --uavs uav1 uav2 scout > my-layout.json

Topic names come from :mod:`cosim.record.topics`, the module the recorder writes with.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from cosim.record import topics

#: The UAV ids of the committed layout (the repository's scenarios use uav1, uav2...).
DEFAULT_UAVS = ("uav1", "uav2", "uav3", "uav4")

#: The per-UAV state fields plotted, with the plot's title.
PLOTS = (("xtrack_m", "cross-track distance (m)"), ("airspeed_mps", "airspeed (m/s)"),
         ("bank_deg", "bank angle (deg)"), ("altitude_m", "altitude (m)"))

#: Series colours in UAV order, matching cosim.record.scene.UAV_PALETTE.
COLORS = ("#1f78b5", "#2ba12b", "#9466bd", "#17bfcf", "#8c574a", "#e378c2", "#bdbd21", "#808080")

def _split(direction: str, first: Any, second: Any, percent: float) -> dict[str, Any]:
    return {"direction": direction, "first": first, "second": second, "splitPercentage": percent}


def layout(uav_ids: tuple[str, ...] = DEFAULT_UAVS) -> dict[str, Any]:
    """The layout as a JSON-ready dict."""
    three_d = {
        "cameraState": {"distance": 110, "perspective": True, "phi": 55, "thetaOffset": 30,
                        "target": [25, 25, 0], "targetOffset": [0, 0, 0],
                        "targetOrientation": [0, 0, 0, 1], "fovy": 45, "near": 0.5, "far": 5000},
        "followMode": "follow-none",
        "followTf": topics.WORLD_FRAME,
        "scene": {"enableStats": False, "labelScaleFactor": 1,
                  "transforms": {"showLabel": True, "axisScale": 2, "editable": False}},
        "transforms": {},
        "topics": {t: {"visible": True} for t in (topics.SCENE, topics.PLAN, topics.UAVS)},
        "layers": {"grid": {"visible": True, "frameLocked": True, "label": "Grid (5 m)",
                            "instanceId": "grid", "layerId": "foxglove.Grid", "size": 100,
                            "divisions": 20, "lineWidth": 1, "color": "#5a6a7a",
                            "position": [25, 25, 0], "rotation": [0, 0, 0], "order": 1}},
        "foxglovePanelTitle": "3D: battlefield, plan, UAVs",
    }
    fixes = [topics.fix_topic(u) for u in uav_ids]
    map_panel = {"layer": "map", "customTileUrl": "", "disabledTopics": [], "followTopic": fixes[0],
                 "topicColors": {t: COLORS[i % len(COLORS)] for i, t in enumerate(fixes)},
                 "zoomLevel": 19, "foxglovePanelTitle": "Map: /uav/*/fix"}
    config: dict[str, Any] = {"3D!cosim": three_d, "map!cosim": map_panel}
    for field, title in PLOTS:
        config[f"Plot!{field}"] = {
            "paths": [{"value": f"{topics.state_topic(u)}.{field}", "enabled": True,
                       "timestampMethod": "receiveTime", "label": u, "color": COLORS[i % len(COLORS)]}
                      for i, u in enumerate(uav_ids)],
            "xAxisVal": "timestamp", "showLegend": True, "legendDisplay": "floating",
            "showXAxisLabels": True, "showYAxisLabels": True, "isSynced": True,
            "sidebarDimension": 240, "foxglovePanelTitle": title,
        }
    config["RosOut!events"] = {"topicToRender": topics.EVENTS, "minLogLevel": 1, "searchTerms": [],
                               "nameFilter": {}, "foxglovePanelTitle": "Events"}
    p = [f"Plot!{f}" for f, _ in PLOTS]
    plots = _split("column", _split("row", p[0], p[1], 50), _split("row", p[2], p[3], 50), 50)
    left = _split("column", "3D!cosim", "RosOut!events", 75)
    right = _split("column", "map!cosim", plots, 40)
    return {
        "configById": config,
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 1},
        "layout": _split("row", left, right, 55),
    }


def dumps(uav_ids: tuple[str, ...] = DEFAULT_UAVS) -> str:
    return json.dumps(layout(uav_ids), indent=2, allow_nan=False) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--uavs", nargs="+", default=list(DEFAULT_UAVS), metavar="ID",
                        help="UAV ids to plot (default: %(default)s)")
    parser.add_argument("--out", metavar="FILE", help="write here instead of stdout")
    args = parser.parse_args(argv)
    text = dumps(tuple(args.uavs))
    if args.out:
        Path(args.out).write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
