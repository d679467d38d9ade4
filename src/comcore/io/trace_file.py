"""The simulation trace as CSV: one row per vessel per sample (written atomically).

Columns: ``t`` (s), ``vessel``, ``x_m`` and ``y_m`` (metres east and north of the
grid's south-west corner), ``heading_deg`` (clockwise from north), ``speed_mps``,
``mode`` (``phase-1``, ``comcore``, ``offline``, ``holding``, ``arrived``,
``moored``), ``cell`` (``x,y``), ``cell_x``, ``cell_y``. Under ``at_goal: leave`` a
vessel's rows stop after the sample she arrives in (she has left the area).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

from comcore.io.atomic import write_text_atomic
from comcore.sim.simulator import Sample

__all__ = ["TRACE_COLUMNS", "write_trace", "trace_csv"]

TRACE_COLUMNS = ("t", "vessel", "x_m", "y_m", "heading_deg", "speed_mps", "mode", "cell", "cell_x", "cell_y")


def trace_csv(samples: list[Sample]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(TRACE_COLUMNS)
    for s in samples:
        w.writerow(
            (
                f"{s.t:.2f}",
                s.vessel,
                f"{s.x:.3f}",
                f"{s.y:.3f}",
                f"{s.heading:.2f}",
                f"{s.speed:.3f}",
                s.mode,
                f"{s.cell[0]},{s.cell[1]}",
                s.cell[0],
                s.cell[1],
            )
        )
    return buf.getvalue()


def write_trace(samples: list[Sample], path: str | Path) -> None:
    write_text_atomic(path, trace_csv(samples))
