"""A bench run's outputs: ``bench.csv`` (its :data:`COLUMNS`), ``bench.md`` (issue 5's :func:`targets`,
worked out from the rows, then every row) and ``bench.png`` (:mod:`.plot`), each written atomically."""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

from comcore.bench.given import by_map, family_of, map_of, side_by_side
from comcore.bench.machine import machine
from comcore.bench.plot import plot
from comcore.bench.solvers import LITERAL, TRACED_UNDER_S, UNMENDED
from comcore.io.atomic import write_text_atomic

__all__ = ["COLUMNS", "NO_TARGETS", "targets", "write", "write_csv", "ms"]

#: The columns of ``bench.csv``, in order (a row's other keys are not written).
COLUMNS = (
    "suite",
    "instance",
    "solver",
    "vessels",
    "side",
    "land",
    "solved",
    "total_s",
    "phase1_s",
    "phase2_s",
    "iterations",
    "steps_added",
    "departures",
    "path_cells",
    "makespan",
    "cost_ratio",
    "peak_mb",
    "conflict_free",
    "motion_valid",
    "note",
)


def write(out: Path, rows: list[dict[str, Any]], partial: bool = False, *, stopped: str | None = None) -> None:
    """``bench.csv``, ``bench.md`` and ``bench.png`` of ``rows`` (``stopped``: the run was interrupted
    after these instances of those it had, e.g. ``"3 of 40"``)."""
    write_csv(out, rows)
    write_text_atomic(out / "bench.md", _markdown(rows, partial, stopped))
    plot(out / "bench.png", rows)


def write_csv(out: Path, rows: list[dict[str, Any]]) -> None:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: _fmt(r.get(k)) for k in COLUMNS})
    write_text_atomic(out / "bench.csv", buf.getvalue())


def _fmt(v: Any) -> Any:
    return f"{v:.6f}" if isinstance(v, float) else ("" if v is None else v)


def ms(v: Any) -> str:
    return "—" if v is None else f"{1000 * v:.1f}"


def targets(rows: list[dict[str, Any]], *, partial: bool = False) -> list[tuple[str, str, str]]:
    """Issue 5's targets, ``(target, measured, verdict)``, from the rows of one run — a ``partial``
    one's (some suites or instances only: ``--suite``, ``--instance``) saying so in each verdict."""
    if partial:
        return [(t, m, f"{v}, on this partial run's instances only") for t, m, v in targets(rows)]
    ours = [r for r in rows if r["solver"] == "comcore"]
    out = []

    def at_100(solver: str) -> dict[str, Any] | None:
        """The row of ``solver`` on the 100-agent peers instance."""
        return next((r for r in rows if r["solver"] == solver and r["suite"] == "peers" and r["vessels"] == 100), None)

    mapf = at_100("comcore")
    t_ours, t_lacam = _time_of(mapf), _time_of(at_100("lacam"))
    if mapf is not None:
        if t_ours is not None and t_lacam is not None:
            measured = f"comcore {ms(t_ours)} ms, lacam {ms(t_lacam)} ms: {t_ours / t_lacam:.2f} × lacam"
            verdict = "met" if t_ours <= t_lacam / 8 else "not met"
            bare = _time_of(at_100(UNMENDED))
            if bare is not None:
                measured += (
                    f" (without the mending rounds, {UNMENDED}: {ms(bare)} ms, {bare / t_lacam:.2f} ×, "
                    f"{'met' if bare <= t_lacam / 8 else 'not met'})"
                )
        else:
            measured = f"comcore {ms(t_ours)} ms, lacam {ms(t_lacam)} ms"
            verdict = "not measured" if t_ours is not None else "not met"
        out.append(("100 vessels, empty 32×32, random, stay: ≤ 1/8 of lacam", measured, verdict))
    big = {
        suite: next(
            (r for r in ours if r["suite"] == suite and r["vessels"] == 1000 and r["side"] == 256 and not r["land"]),
            None,
        )
        for suite in ("open", "scaling")
    }
    if any(big.values()):
        said, met = [], {}
        for suite, label in (("open", "random traffic"), ("scaling", "transit from the borders")):
            r = big[suite]
            if r is not None:
                t = _time_of(r)
                said.append(f"{label} {ms(t)} ms" if t is not None else f"{label}: {r.get('note') or 'not solved'}")
                met[suite] = t is not None and t < 5
        if met.get("open") and "scaling" not in met:
            verdict = "met on random traffic (transit not run)"
        elif all(met.values()):
            verdict = "met"
        elif met.get("open"):
            verdict = "met on random traffic, not on transit"
        else:
            verdict = "not met"
        out.append(("1000 vessels on 256×256 open water: < 5 s", "; ".join(said), verdict))
    sparse = [r for r in ours if r["suite"] == "scaling" and r["vessels"] <= 10 and r.get("solved")]
    if sparse:
        calm = [r for r in sparse if not r.get("iterations")]
        ok = [r for r in sparse if r["phase2_s"] <= r["phase1_s"]]
        ok_calm = [r for r in calm if r["phase2_s"] <= r["phase1_s"]]
        out.append(
            (
                "phase 2 ≤ phase 1 on sparse traffic (transit, ≤ 10 vessels)",
                f"{len(ok)} of {len(sparse)} instances; {len(ok_calm)} of {len(calm)} of those with no conflict",
                "met" if len(ok) == len(sparse) else "not met",
            )
        )
    paper = [r for r in ours if r["suite"] == "paper"]
    if paper:
        slow = [r for r in paper if _time_of(r) is None or _time_of(r) >= 0.001]
        measured = f"{len(paper) - len(slow)} of {len(paper)} under 1 ms; slowest {_slowest(paper)}"
        literal = [r for r in rows if r["solver"] == LITERAL and r["suite"] == "paper"]
        if literal:
            fast = [r for r in literal if _time_of(r) is not None and _time_of(r) < 0.001]
            measured += (
                f" (the paper's literal method, {LITERAL}: {len(fast)} of {len(literal)} under 1 ms; "
                f"slowest {_slowest(literal)})"
            )
        out.append(("the paper's 7×7 scenes under 1 ms in-process", measured, "met" if not slow else "not met"))
    memory = _memory_target(ours)
    if memory is not None:
        out.append(memory)
    return out


def _time_of(r: dict[str, Any] | None) -> float | None:
    """A row's time, if it solved (``None``: no row, or not solved)."""
    return None if r is None or not r.get("solved") else r.get("total_s")


def _slowest(rows: list[dict[str, Any]]) -> str:
    """The slowest of ``rows`` (an unsolved one first), named with its time: for the targets."""
    worst = max(rows, key=lambda r: float("inf") if _time_of(r) is None else _time_of(r))
    if not worst.get("solved"):
        return f"{worst['instance']} not solved"
    return f"{worst['instance']} {ms(_time_of(worst))} ms"


#: The memory target is judged on the instances whose plans have at least this many cells in all,
#: where what a solve needs whatever its size (the interpreter's, the first arrays) no longer counts.
MEMORY_FROM_CELLS = 10_000
#: ... and met if their peak grows no faster than linearly with the cells: a least-squares slope of
#: log peak on log cells of at most this (1: linear; a search-bound crowd adds a constant per grid).
MEMORY_SLOPE = 1.1


def _memory_target(ours: list[dict[str, Any]]) -> tuple[str, str, str] | None:
    """``memory linear in the total length of the paths``, from the traced peaks (tracemalloc) of the
    transit and random-traffic instances: the KB per path cell, and the slope of log peak on log
    cells over the instances of :data:`MEMORY_FROM_CELLS` cells or more."""
    import math
    from statistics import linear_regression

    measured = [
        (r["path_cells"], r["peak_mb"])
        for r in ours
        if r["suite"] in ("scaling", "open") and r.get("peak_mb") and r.get("path_cells")
    ]
    if not measured:
        return None
    per_cell = [mb * 1024 / cells for cells, mb in measured]
    large = [(cells, mb) for cells, mb in measured if cells >= MEMORY_FROM_CELLS]
    unmeasured = [r for r in ours if r["suite"] in ("scaling", "open") and not r.get("peak_mb")]
    said = f"{min(per_cell):.1f}–{max(per_cell):.1f} KB per path cell over {len(measured)} instances"
    if unmeasured:
        said += f" ({len(unmeasured)} not traced: unsolved, or over {TRACED_UNDER_S:g} s)"
    if len(large) < 3 or max(c for c, _ in large) < 4 * min(c for c, _ in large):
        return ("memory linear in the total length of the paths", said, "not measured (too few large instances)")
    slope = linear_regression([math.log(c) for c, _ in large], [math.log(mb) for _, mb in large]).slope
    big = [mb * 1024 / cells for cells, mb in large]
    said += (
        f"; {min(big):.2f}–{max(big):.2f} KB over the {len(large)} instances of {MEMORY_FROM_CELLS:,} path cells"
        f" or more, peak ∝ cells^{slope:.2f}"
    )
    return ("memory linear in the total length of the paths", said, "met" if slope <= MEMORY_SLOPE else "not met")


#: What a run says when none of issue 5's targets can be worked out from its instances (a partial
#: run of the MovingAI suite, say) — rather than an empty table.
NO_TARGETS = "None of the targets can be worked out from this run's instances (`comcore bench` runs them all)."


def _markdown(rows: list[dict[str, Any]], partial: bool = False, stopped: str | None = None) -> str:
    from comcore.planning import compiled

    lines = ["# comcore bench", "", "## Targets (issue 5), from this run", ""]
    if stopped:
        lines += [f"**Interrupted** after {stopped} instances: each target is worked out from those.", ""]
    elif partial:
        lines += ["A partial run (`--suite`, `--instance`): each target is worked out from the instances run.", ""]
    resumed = len({r["instance"] for r in rows if r.get("kept")})
    if resumed:
        lines += [
            f"Resumed (`--resume`): the rows of {resumed} instance{'s' if resumed > 1 else ''} come from an earlier"
            " sitting of this folder, timed then.",
            "",
        ]
    found = targets(rows, partial=partial)
    if found:
        lines += ["| target | measured | |", "|---|---|---|"]
        lines += [f"| {a} | {b} | {c} |" for a, b, c in found]
    else:
        lines += [NO_TARGETS]
    lines += [
        "",
        "## Every instance",
        "",
        f"Machine: {machine()}.",
        f"Compiled loops (numba, extra `fast`): {'on' if compiled.ENABLED else 'off (pure Python)'}.",
        "Times in milliseconds on this machine. The peers (pymapf) solve a **relaxed** problem: their",
        "vessels may wait anywhere, reverse, and have no heading, and their plans know nothing of COLREGs.",
        "Every peer plan is checked by comcore's validator: *conflict-free* is safety (no shared cell, no",
        "swap); *motion-valid* also requires comcore's motion rule (no reversal, holds reported).",
        f"On the peers instances, *{UNMENDED}* is comcore without its rounds of mending a finished plan's",
        "breaches (`solve --mending-rounds 0`): quicker in dense traffic, with more Rule 2(b) departures.",
        f"On the paper's scenes, *{LITERAL}* is the paper's literal method (`solve --method paper`): it",
        "judges no close quarters, so looks for no Rule 2(b) departures, and stops where SPEC §3's gaps stop it.",
        "Where the peers run, *cost / bound* is a plan's sum of costs (each vessel's arrival step, a peer's final",
        "waits left out) over the sum of each vessel's shortest way alone (`comcore.bench.lower_bound`): 1 is",
        "no vessel delayed; every solver's plan is at least 1.",
    ]
    if any(r["suite"] == "movingai" and "-comcore-" in r["instance"] for r in rows):
        lines += [
            "A MovingAI instance named `…-comcore-1-k…` takes its agents from a scenario comcore made for that map",
            "the benchmark's way (`comcore.bench.random_scen`), not from the benchmark's own files.",
        ]
    lines += [
        "",
        "| suite | instance | solver | vessels | solved | total | phase 1 | phase 2 | iterations | steps added |"
        " Rule 2(b) departures | path cells | makespan | cost / bound | peak MB | conflict-free | motion-valid"
        " | note |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        peak = r.get("peak_mb")
        lines.append(
            f"| {r['suite']} | {r['instance']} | {r['solver']} | {r['vessels']} | {'yes' if r.get('solved') else 'no'} "
            f"| {ms(r.get('total_s'))} | {ms(r.get('phase1_s'))} | {ms(r.get('phase2_s'))} "
            f"| {r.get('iterations', '—')} | {r.get('steps_added', '—')} | {_dash(r.get('departures'))} "
            f"| {r.get('path_cells', '—')} | {r.get('makespan', '—')} | {_ratio(r.get('cost_ratio'))} "
            f"| {'—' if peak is None else f'{peak:.1f}'} | {_yn(r.get('conflict_free'))} "
            f"| {_yn(r.get('motion_valid'))} "
            f"| {r.get('note', '')} |"
        )
    families: dict[str, set[str]] = {}
    for r in rows:
        if r["suite"] == "movingai":
            families.setdefault(map_of(r), set()).add(family_of(r))
    if any(len(f) > 1 for f in families.values()):  # (a map with several scenario files: --movingai)
        lines += ["", "## MovingAI, by map and fleet size", ""]
        lines += ["Each map's scenario files, first k agents; a solver that failed one at a smaller k was not run."]
        lines += ["", *by_map(rows)]
    elif families:  # (one file a map: the bench's own suite, or one file each given)
        lines += ["", "## MovingAI, side by side", ""]
        lines += ["Milliseconds, the quickest in bold; first k agents, `stay`; a solver that failed at a smaller k"]
        lines += ["was not run. The peers solve a relaxed problem (see above).", "", *side_by_side(rows)]
    return "\n".join(lines) + "\n"


def _ratio(v: Any) -> str:
    return "—" if v is None else f"{v:.3f}"


def _dash(v: Any) -> Any:
    return "—" if v is None else v


def _yn(v: Any) -> str:
    return "—" if v is None else ("yes" if v else "no")
