"""A vessel of the fleet: where it starts, where it goes, and which way it faces."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from comcore.model.geometry import Cell, Heading

__all__ = ["Vessel"]


@dataclass(frozen=True)
class Vessel:
    """One vessel. ``heading=None`` means the first move is free.

    ``meta`` is carried through untouched; the planner ignores it.
    """

    id: str
    start: Cell
    goal: Cell
    heading: Heading | None = None
    meta: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))
