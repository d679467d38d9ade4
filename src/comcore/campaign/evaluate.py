"""One scene in, one result row out; a chunk of scenes in, a list of rows out (what a task runs).

Rows hold only plain values so they travel between processes and machines unchanged.
Timing columns (``phase1_s``, ``phase2_s``, ``sim_s``) are the only ones that may differ
between two runs of one spec.
"""

from __future__ import annotations

import time
from collections import Counter
from typing import Any

from comcore.campaign.spec import CampaignSpec, Family, spec_from_mapping

__all__ = ["COLUMNS", "TIMING_COLUMNS", "evaluate_scene", "run_chunk"]

#: (name, type) of every result column, in order; types are for the Parquet schema.
COLUMNS: tuple[tuple[str, str], ...] = (
    ("family", "str"),
    ("index", "int"),
    ("seed", "int"),
    ("traffic", "str"),
    ("width", "int"),
    ("height", "int"),
    ("land", "float"),
    ("at_goal", "str"),
    ("vessels", "int"),
    ("status", "str"),
    ("reason", "str"),
    ("iterations", "int"),
    ("encounters", "int"),
    ("enc_head_on", "int"),
    ("enc_crossing", "int"),
    ("enc_overtaking", "int"),
    ("enc_obstruction", "int"),
    ("departures", "int"),
    ("waits", "int"),
    ("steps_added", "int"),
    ("valid", "bool"),
    ("cq_judged", "int"),
    ("cq_compliant", "int"),
    ("sim_min_separation_m", "float"),
    ("sim_min_hull_clearance_m", "float"),
    ("sim_disagreements", "int"),
    ("sim_all_arrived", "bool"),
    ("phase1_s", "float"),
    ("phase2_s", "float"),
    ("sim_s", "float"),
    # (added in session 23, last so that a reader by position keeps its columns; older chunks read null)
    ("fleet_replan", "bool"),
)
TIMING_COLUMNS = ("phase1_s", "phase2_s", "sim_s")
#: The status of a scene the family's generator placed no vessel in (nothing to plan).
NO_VESSEL = "no-vessel"


def evaluate_scene(
    family: Family, index: int, steps: tuple[str, ...], max_expansions: int | None = None
) -> dict[str, Any]:
    """Generate, solve (within ``max_expansions``, if given), and (per ``steps``) check and
    simulate one scene."""
    from comcore.errors import NoPathError
    from comcore.planning.close_quarters import judge_plan
    from comcore.planning.solver import solve
    from comcore.planning.validate import validate_plan

    sc = family.scene(index)
    row: dict[str, Any] = {name: None for name, _ in COLUMNS}
    row.update(
        family=family.name,
        index=index,
        seed=family.scene_seed(index),
        traffic=family.traffic,
        width=family.width,
        height=family.height,
        land=family.land,
        at_goal=family.at_goal,
        vessels=len(sc.vessels),
    )
    if not sc.vessels:  # (a family's land can leave a small grid no room for any voyage)
        row.update(
            status=NO_VESSEL,
            reason=f"no vessel could be placed: {family.land:.0%} land on {family.width} × {family.height}",
        )
        return row
    try:
        sol = solve(sc, max_expansions=max_expansions)
    except NoPathError as exc:
        row.update(status="no-path", reason=str(exc))
        return row
    types = Counter(e.type for e in sol.encounters)
    row.update(
        status=sol.status,
        reason=sol.unresolved[0].reason if sol.unresolved else "",
        iterations=sol.iterations,
        encounters=len(sol.encounters),
        enc_head_on=types["head-on"],
        enc_crossing=types["crossing"],
        enc_overtaking=types["overtaking"],
        enc_obstruction=types["obstruction"],
        departures=len(sol.departures),
        fleet_replan=any(e.fleet_replan for e in sol.encounters),
        waits=sum(len(ts) for ts in sol.speed_changes().values()),
        steps_added=sum(sol.steps_added().values()),
        phase1_s=sol.timing["phase1_s"],
        phase2_s=sol.timing["phase2_s"],
    )
    if "check" in steps:
        row["valid"] = not validate_plan(sc, sol.paths, reported_holds=sol.speed_changes())
        judged = [e for e in judge_plan(sc, sol.paths) if e.judged]
        row.update(cq_judged=len(judged), cq_compliant=sum(e.compliant for e in judged))
    if "simulate" in steps and sol.solved:
        from comcore.sim.metrics import summarise
        from comcore.sim.simulator import simulate

        t0 = time.perf_counter()
        summary = summarise(simulate(sc, sol))
        row.update(
            sim_min_separation_m=summary["min_separation_m"],
            sim_min_hull_clearance_m=summary["min_hull_clearance_m"],
            sim_disagreements=summary["disagreements"],
            sim_all_arrived=summary["all_arrived"],
            sim_s=round(time.perf_counter() - t0, 6),
        )
    return row


#: A chunk of a family whose fleets reach this many vessels runs the compiled loops (when installed)
#: from its first scene: the paper's ten vessels 7.7 → 3.3 ms a scene, 100 on 32 × 32 0.40 → 0.12 s.
PREFER_COMPILED_FROM = 10
#: ... and so does a chunk of a family of this many scenes, whatever its fleets: the loops save the
#: small scenes about a quarter of their time (2–4 vessels on 7 × 7, solve + check: 1.89 against
#: 2.45 ms a scene in one process, best of 6 × 1000, docs/campaigns.md), so loading them (0.5–1.3 s
#: a process) is won back once a process evaluates ~2 300 such scenes — serially, or shared by a
#: pool of two. A family of a few hundred or thousand small scenes stays in Python.
PREFER_COMPILED_SCENES = 5000


def run_chunk(
    spec_doc: dict[str, Any], family: str, start: int, stop: int, planner: dict[str, str] | None = None
) -> list[dict[str, Any]]:
    """Evaluate scenes ``start..stop-1`` of ``family`` (a picklable task: the spec travels as a mapping),
    first checking that this process is the driver's ``planner`` (:func:`~comcore.campaign.made_by.check_worker`)."""
    from comcore.campaign.made_by import check_worker
    from comcore.planning import compiled

    check_worker(planner)
    spec: CampaignSpec = spec_from_mapping(spec_doc, "campaign")
    fam = spec.family(family)
    if fam.vessels[1] >= PREFER_COMPILED_FROM or fam.count >= PREFER_COMPILED_SCENES:  # (the load won back)
        compiled.prefer()
    return [evaluate_scene(fam, k, spec.steps, spec.max_expansions) for k in range(start, stop)]
