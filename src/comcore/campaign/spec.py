"""The campaign spec: scenario families and what to do with each scene; checked like a scenario file.

```yaml
name: transit-smoke
families:
  - name: transit-15
    count: 200                      # scenes in this family
    grid: {width: 15, height: 15, cell_size: 10}
    vessels: 10                     # or [low, high]: drawn per scene
    traffic: transit                # transit | harbour | random
    land: 0.05                      # share of blocked cells
    at_goal: leave                  # leave | stay
    seed: 1
steps: [solve, check]               # and optionally simulate
chunk_size: 100                     # scenes per task (default 200)
max_expansions: 2000000             # optional: bound on each scene's search work (see solve)
```

A scene whose solve reaches ``max_expansions`` is recorded ``unresolved`` with the reason, so one
pathological scene cannot stall a campaign; the bound is counted, not timed, so the rows are
the same on every machine.

A scene is generated from its family's seed and its index alone, so a campaign is
reproducible from its spec.
"""

from __future__ import annotations

import random
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from comcore.errors import InputError
from comcore.io.documents import read_document
from comcore.model.grid import MAX_SIDE, cell_size_problem
from comcore.model.scenario import AtGoal, Scenario

__all__ = ["Family", "CampaignSpec", "load_spec", "spec_from_mapping", "TRAFFIC", "STEPS"]

TRAFFIC = ("transit", "harbour", "random")
STEPS = ("solve", "check", "simulate")


class CampaignSpecError(InputError):
    """A campaign spec breaks its schema."""


@dataclass(frozen=True)
class Family:
    name: str
    count: int
    width: int
    height: int
    cell_size: float
    vessels: tuple[int, int]
    traffic: str
    land: float
    at_goal: str
    seed: int

    def scene_seed(self, index: int) -> int:
        return self.seed * 1_000_000 + index

    def scene(self, index: int) -> Scenario:
        """Scene ``index`` of the family: the same on every machine, in every process."""
        from comcore import traffic

        seed = self.scene_seed(index)
        lo, hi = self.vessels
        n = lo if lo == hi else random.Random(f"fleet/{self.name}/{seed}").randint(lo, hi)
        make = {"transit": traffic.transit_scene, "harbour": traffic.harbour_scene, "random": traffic.random_scene}[
            self.traffic
        ]
        sc = make(
            seed,
            width=self.width,
            height=self.height,
            vessels=n,
            land=self.land,
            at_goal=AtGoal(self.at_goal),
            cell_size=self.cell_size,
        )
        return Scenario(f"{self.name}-{index}", sc.grid, sc.vessels, sc.at_goal)


@dataclass(frozen=True)
class CampaignSpec:
    name: str
    families: tuple[Family, ...]
    steps: tuple[str, ...]
    chunk_size: int
    max_expansions: int | None = None

    def chunks(self) -> list[tuple[str, int, int]]:
        """``(family, start, stop)`` of every chunk, in a fixed order."""
        out = []
        for f in self.families:
            for start in range(0, f.count, self.chunk_size):
                out.append((f.name, start, min(f.count, start + self.chunk_size)))
        return out

    def family(self, name: str) -> Family:
        return next(f for f in self.families if f.name == name)

    @property
    def scenes(self) -> int:
        return sum(f.count for f in self.families)


def load_spec(path: str | Path) -> CampaignSpec:
    p = Path(path)
    return spec_from_mapping(read_document(p, error=CampaignSpecError), str(p), default_name=p.stem)


def _fail(src: str, field: str | None, problem: str) -> CampaignSpecError:
    return CampaignSpecError(src, field, problem)


def _keys(src: str, value: Any, field: str | None, allowed: set[str]) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise _fail(src, field, "must be a mapping")
    for k in value:
        if k not in allowed:
            raise _fail(src, field, f"unknown key {k!r} (allowed: {', '.join(sorted(allowed))})")
    return value


def _int(src: str, value: Any, field: str, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise _fail(src, field, f"must be an integer between {low} and {high}, not {value!r}")
    return value


def spec_from_mapping(data: Any, src: str, *, default_name: str = "campaign") -> CampaignSpec:
    top = _keys(src, data, None, {"name", "families", "steps", "chunk_size", "max_expansions"})
    name = top.get("name", default_name)
    if not isinstance(name, str) or not name.strip():
        raise _fail(src, "name", "must be a non-empty string")
    raw = top.get("families")
    if not isinstance(raw, list) or not raw:
        raise _fail(src, "families", "must be a non-empty list")
    families = tuple(_family(src, f, f"families[{k}]") for k, f in enumerate(raw))
    if len({f.name for f in families}) != len(families):
        raise _fail(src, "families", "family names must be unique")
    steps = top.get("steps", ["solve", "check"])
    if not isinstance(steps, list) or not steps or any(s not in STEPS for s in steps):
        raise _fail(src, "steps", f"must be a list of {', '.join(STEPS)}, not {steps!r}")
    chunk = _int(src, top.get("chunk_size", 200), "chunk_size", 1, 100_000)
    ordered = tuple(s for s in STEPS if s in steps or s == "solve")
    work = top.get("max_expansions")
    work = None if work is None else _int(src, work, "max_expansions", 1, 10**12)
    return CampaignSpec(name, families, ordered, chunk, work)


def _family(src: str, raw: Any, field: str) -> Family:
    f = _keys(src, raw, field, {"name", "count", "grid", "vessels", "traffic", "land", "at_goal", "seed"})
    for key in ("name", "count", "grid", "vessels"):
        if key not in f:
            raise _fail(src, f"{field}.{key}", "missing")
    if not isinstance(f["name"], str) or not f["name"].strip() or "/" in f["name"]:
        raise _fail(src, f"{field}.name", "must be a non-empty string without '/'")
    count = _int(src, f["count"], f"{field}.count", 1, 10_000_000)
    g = _keys(src, f["grid"], f"{field}.grid", {"width", "height", "cell_size"})
    width = _int(src, g.get("width"), f"{field}.grid.width", 3, MAX_SIDE)
    height = _int(src, g.get("height"), f"{field}.grid.height", 3, MAX_SIDE)
    size = g.get("cell_size", 10)
    problem = cell_size_problem(size)
    if problem is not None:
        raise _fail(src, f"{field}.grid.cell_size", problem)
    v = f["vessels"]
    if isinstance(v, list) and len(v) == 2:
        lo = _int(src, v[0], f"{field}.vessels[0]", 1, 100_000)
        hi = _int(src, v[1], f"{field}.vessels[1]", lo, 100_000)
    else:
        lo = hi = _int(src, v, f"{field}.vessels", 1, 100_000)
    traffic = f.get("traffic", "transit")
    if traffic not in TRAFFIC:
        raise _fail(src, f"{field}.traffic", f"must be one of {', '.join(TRAFFIC)}, not {traffic!r}")
    if traffic == "harbour":
        _harbour_fits(src, field, height)
    land = f.get("land", 0.0)
    if isinstance(land, bool) or not isinstance(land, (int, float)) or not 0 <= land < 0.6:
        raise _fail(src, f"{field}.land", f"must be a share of cells from 0 to 0.6, not {land!r}")
    at_goal = f.get("at_goal", "leave")
    if at_goal not in ("leave", "stay"):
        raise _fail(src, f"{field}.at_goal", f"must be 'leave' or 'stay', not {at_goal!r}")
    seed = _int(src, f.get("seed", 0), f"{field}.seed", 0, 2**31)
    return Family(f["name"], count, width, height, float(size), (lo, hi), traffic, float(land), at_goal, seed)


def _harbour_fits(src: str, field: str, height: int) -> None:
    from comcore.traffic import HARBOUR_MIN_HEIGHT  # (here, for a harbour family only: the scene makers import numpy)

    if height < HARBOUR_MIN_HEIGHT:
        raise _fail(
            src,
            f"{field}.grid.height",
            f"harbour traffic needs a grid at least {HARBOUR_MIN_HEIGHT} cells high (berths, the breakwater and "
            f"water north of it), not {height}",
        )
