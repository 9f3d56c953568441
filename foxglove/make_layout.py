"""Write the Foxglove layout for cosim logs (``foxglove/cosim-layout.json``).

The static layout fits the thesis's 50 m scenarios; every log also stores the layout of its
own scenario (``LOG.layout.json`` beside it, and the attachment ``layout.json``). The
generator is :func:`cosim.record.layout.layout`::

    python foxglove/make_layout.py --out foxglove/cosim-layout.json   # the committed file
    python foxglove/make_layout.py --uavs uav1 uav2 scout > my-layout.json
    python foxglove/make_layout.py --scenario my.yaml > my-layout.json  # field and UAVs of a scenario
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cosim.record.layout import DEFAULT_UAVS, layout, scenario_layout
from cosim.record.layout import dumps as dumps_layout


def dumps(uav_ids: tuple[str, ...] = DEFAULT_UAVS) -> str:
    """The static layout's text for ``uav_ids`` on a 50 m field."""
    return dumps_layout(layout(uav_ids))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--uavs", nargs="+", default=list(DEFAULT_UAVS), metavar="ID",
                        help="UAV ids to plot (default: %(default)s)")
    parser.add_argument("--scenario", metavar="FILE", help="fit the layout to this scenario (field and UAVs)")
    parser.add_argument("--out", metavar="FILE", help="write here instead of stdout")
    args = parser.parse_args(argv)
    if args.scenario:
        from cosim.scenario import load_scenario

        text = dumps_layout(scenario_layout(load_scenario(args.scenario)))
    else:
        text = dumps(tuple(args.uavs))
    if args.out:
        Path(args.out).write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
