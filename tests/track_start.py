"""Start a freight car on a synthesised alignment, for tests that simulate it on random track.

Each truck is placed at the alignment under its centre and the body under the car's centre, with
the leading wheelset at the track's position ``spread`` (the wheelsets' spread [m]), so that every
wheelset's delayed input lies on the track from the first step.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from freightdyn.track import TrackIrregularities


def start_on_track(md: dict[str, Any], tr: TrackIrregularities) -> tuple[dict[str, float], float, float]:
    """Initial lateral displacements [m] of trucks and body, the wheelsets' spread [m] and the
    leading wheelset's position [m], from the model dictionary ``md`` and the track ``tr``."""
    wr = [e for e in md["elements"] if e["type"] == "wheel_rail"]
    lead = max(e["position"] for e in wr)
    spread = lead - min(e["position"] for e in wr)
    init: dict[str, float] = {}
    for truck in ("front_truck", "rear_truck"):
        centre = float(np.mean([e["position"] for e in wr if e["name"].startswith(truck)]))
        init[f"{truck}.lateral"] = float(np.interp(spread - (lead - centre), tr.distance, tr["alignment"]))
    init["body.lateral"] = float(np.interp(spread - lead, tr.distance, tr["alignment"]))
    return init, spread, lead
