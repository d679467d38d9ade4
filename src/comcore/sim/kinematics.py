"""A kinematic vessel: position, heading and speed, with turn-rate and acceleration limits.

Headings are degrees clockwise from north (SPEC §1), so a vessel on heading ``ψ`` at
speed ``u`` moves ``(u sin ψ, u cos ψ)`` metres per second east and north.

>>> s = ShipState(0.0, 0.0, 90.0, 1.0)
>>> s = advance(s, heading_cmd=90.0, speed_cmd=1.0, dt=1.0, turn_rate=30.0, accel=0.5)
>>> round(s.x, 6), round(s.y, 6)
(1.0, 0.0)
>>> advance(s, heading_cmd=180.0, speed_cmd=1.0, dt=1.0, turn_rate=30.0, accel=0.5).heading
120.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["ShipState", "advance", "angle_diff", "ACCEL_MPS2"]

#: Speed change limit, m/s²: the kayak reaches 2 knots from rest in about 2 s.
ACCEL_MPS2 = 0.5


@dataclass(frozen=True)
class ShipState:
    """Where a vessel is (metres east, north of the grid's south-west corner) and how she moves."""

    x: float
    y: float
    heading: float  # degrees clockwise from north, in [0, 360)
    speed: float  # m/s over ground


def angle_diff(target: float, current: float) -> float:
    """The signed turn from ``current`` to ``target`` in degrees, in (-180, 180]; positive is to starboard."""
    d = (target - current + 180.0) % 360.0 - 180.0
    return 180.0 if d == -180.0 else d


def advance(
    s: ShipState, *, heading_cmd: float, speed_cmd: float, dt: float, turn_rate: float, accel: float = ACCEL_MPS2
) -> ShipState:
    """One step of ``dt`` seconds towards the commanded heading and speed, within the limits."""
    turn = max(-turn_rate * dt, min(turn_rate * dt, angle_diff(heading_cmd, s.heading)))
    heading = (s.heading + turn) % 360.0
    dv = max(-accel * dt, min(accel * dt, speed_cmd - s.speed))
    speed = max(0.0, s.speed + dv)
    rad = math.radians(heading)
    return ShipState(s.x + speed * math.sin(rad) * dt, s.y + speed * math.cos(rad) * dt, heading, speed)
