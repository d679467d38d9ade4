"""A vessel of the fleet: where it starts, where it goes, and which way it faces."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from comcore.model.geometry import Cell, Heading

__all__ = ["Vessel", "DEFAULT_SPEED_MPS", "DEFAULT_LENGTH_M", "DEFAULT_TURN_RATE_DPS"]


#: The paper's ASV "Dolphin": a 2.4 m kayak running at about 2 knots.
DEFAULT_SPEED_MPS = 2 * 1852 / 3600  # 2 knots = 1.029 m/s
DEFAULT_LENGTH_M = 2.4
#: A differential-thrust kayak turns briskly; 30 °/s turns a 90° corner in 3 s (a third of a 10 m cell).
DEFAULT_TURN_RATE_DPS = 30.0


@dataclass(frozen=True)
class Vessel:
    """One vessel. ``heading=None`` means the first move is free.

    ``speed`` (m/s, her cruising speed), ``length`` (m) and ``turn_rate`` (°/s, the
    most she turns in a second) matter only in motion (``comcore simulate``); the grid
    planner ignores them, and ``meta``, which is carried through untouched.
    """

    id: str
    start: Cell
    goal: Cell
    heading: Heading | None = None
    meta: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))
    speed: float = DEFAULT_SPEED_MPS
    length: float = DEFAULT_LENGTH_M
    turn_rate: float = DEFAULT_TURN_RATE_DPS
