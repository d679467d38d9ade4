"""What a run says: the closest approach, each vessel's voyage against her phase-1 plan, replans."""

from __future__ import annotations

import math
from collections import defaultdict
from typing import Any

from comcore.sim.simulator import SimResult

__all__ = ["summarise", "closest_approach", "hulls_touched"]


def closest_approach(result: SimResult) -> dict[str, Any]:
    """The smallest centre-to-centre distance between any two vessels, when, and the hull clearance
    (distance less half of each length: hulls taken as circles of their length)."""
    by_t: dict[float, list] = defaultdict(list)
    for s in result.samples:
        by_t[s.t].append(s)
    best: dict[str, Any] = {"separation_m": math.inf, "t": None, "vessels": None, "hull_clearance_m": math.inf}
    lengths = {v.id: v.length for v in result.scenario.vessels}
    for t, ss in by_t.items():
        for i, a in enumerate(ss):
            for b in ss[i + 1 :]:
                d = math.hypot(a.x - b.x, a.y - b.y)
                clearance = d - (lengths[a.vessel] + lengths[b.vessel]) / 2
                if clearance < best["hull_clearance_m"]:
                    best = {"separation_m": d, "t": t, "vessels": [a.vessel, b.vessel], "hull_clearance_m": clearance}
    return best


def hulls_touched(summary: dict[str, Any]) -> bool:
    """Whether the run :func:`summarise` summed up brought two hulls together (no closest approach,
    ``None``, is no touch)."""
    clearance = summary["min_hull_clearance_m"]
    return clearance is not None and clearance < 0


def summarise(result: SimResult) -> dict[str, Any]:
    """The run summary (``comcore simulate --json`` prints it). The closest approach's fields are
    ``None`` when no two vessels are ever at sea at one time."""
    L = result.scenario.grid.cell_size
    closest = closest_approach(result)
    vessels = {}
    for v in result.scenario.vessels:
        p1 = result.phase1[v.id]
        planned_m = (len(p1) - 1) * L
        planned_s = (len(p1) - 1) * result.step_s
        arrived = result.arrival_s[v.id]
        vessels[v.id] = {
            "arrived": arrived is not None,
            "time_s": None if arrived is None else round(arrived, 2),
            "phase1_time_s": round(planned_s, 2),
            "distance_m": round(result.distance_m[v.id], 2),
            "phase1_distance_m": round(planned_m, 2),
            "replans": len(result.plans[v.id]) - 1,  # the first plan is her phase-1 path (or the solution's)
        }
    # No two vessels ever at sea at one time (a fleet of one, say): no closest approach, and null
    # rather than an infinity, which JSON cannot carry.
    apart = closest["t"] is None
    return {
        "scenario": result.scenario.name,
        "step_s": round(result.step_s, 3),
        "min_separation_m": None if apart else round(closest["separation_m"], 3),
        "min_separation_t": closest["t"],
        "min_separation_vessels": closest["vessels"],
        "min_hull_clearance_m": None if apart else round(closest["hull_clearance_m"], 3),
        "replans": len(result.events),
        "disagreements": sum(not e.agreed for e in result.events),
        "failed_replans": sum(e.status == "failed" for e in result.events),
        "all_arrived": all(v["arrived"] for v in vessels.values()),
        "vessels": vessels,
        "events": [
            {
                "t": round(e.t, 2),
                "vessels": list(e.vessels),
                "agreed": e.agreed,
                "status": e.status,
                "encounters": e.encounters,
                "detail": e.detail,
            }
            for e in result.events
        ],
    }
