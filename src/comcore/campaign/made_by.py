"""Which planner made a campaign's rows: comcore's version and a digest of its sources.

A results folder is resumed chunk by chunk, possibly days later and on other machines, so
the rows of one folder could come from two planners: a comcore upgraded between two runs,
or a cluster whose workers have different installs. Their rows would sit in one table as
if one planner had made them. So the folder records its planner (``made_by.json``) when it
is started, a resumed run with another planner is refused, and every worker checks that it
is the driver's planner before it evaluates a scene (:func:`check_worker`).

The planner is named by the version *and* a digest of every ``.py`` file of the installed
package: a development checkout keeps its version across commits that change plans. So the
digest also changes for an edit that changes no row (a comment); such a folder is refused
too — the conservative side, since no check short of re-running can tell the two apart.
"""

from __future__ import annotations

import hashlib
from functools import cache
from pathlib import Path

from comcore.errors import ComcoreError

__all__ = ["made_by", "describe", "check_worker", "PlannerMismatchError"]


class PlannerMismatchError(ComcoreError):
    """A worker is not the planner its driver is."""


@cache
def made_by() -> dict[str, str]:
    """``{"comcore": version, "sources": digest}`` of this process's comcore (16 hex digits of
    SHA-256 over each source file's path within the package and its bytes, in path order)."""
    import comcore

    root = Path(comcore.__file__).parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py"), key=lambda p: p.relative_to(root).as_posix()):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return {"comcore": comcore.__version__, "sources": digest.hexdigest()[:16]}


def describe(planner: dict[str, str]) -> str:
    """``comcore 0.1.0 (sources 1a2b3c4d5e6f7a8b)``."""
    return f"comcore {planner.get('comcore', '?')} (sources {planner.get('sources', '?')})"


def check_worker(expected: dict[str, str] | None) -> None:
    """In a worker: raise :class:`PlannerMismatchError` unless this process is the planner ``expected``
    (the driver's :func:`made_by`; ``None``: no check)."""
    if expected is not None and made_by() != expected:
        raise PlannerMismatchError(
            f"a worker runs {describe(made_by())}, the campaign {describe(expected)}: its rows would mix two "
            "planners; install the same comcore on every worker"
        )
