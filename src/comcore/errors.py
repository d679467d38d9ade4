"""The exception hierarchy: every failure comcore reports is a :class:`ComcoreError`.

The command line turns these into one readable line and an exit code; nothing
else in the package catches broadly.
"""

from __future__ import annotations

__all__ = [
    "ComcoreError",
    "InputError",
    "ScenarioError",
    "SolutionFileError",
    "OutputError",
    "NoPathError",
    "MissingExtraError",
]


class ComcoreError(Exception):
    """Base class of every error comcore raises on purpose."""


class InputError(ComcoreError):
    """A file the user gave is unusable: names the file, the field and the problem."""

    def __init__(self, source: str, field: str | None, problem: str) -> None:
        self.source = source
        self.field = field
        self.problem = problem
        where = f"{source}: {field}: " if field else f"{source}: "
        super().__init__(where + problem)


class ScenarioError(InputError):
    """A scenario file or mapping breaks the schema or the rules of SPEC §1."""


class SolutionFileError(InputError):
    """A solution file cannot be read as ``comcore.solution/1``."""


class OutputError(InputError, OSError):
    """A file or folder comcore was asked to write cannot be written (no such place, no permission,
    a full disk): names it and the system's reason. Also an :class:`OSError`, so that a caller who
    catches those around a write still does."""


class NoPathError(ComcoreError):
    """Phase 1 found no path for a vessel: the scenario is valid but cannot be solved."""

    def __init__(self, vessel_id: str, reason: str) -> None:
        self.vessel_id = vessel_id
        self.reason = reason
        super().__init__(f"vessel {vessel_id!r}: {reason}")


class MissingExtraError(ComcoreError):
    """An optional dependency a command needs is not installed (the message says which extra)."""
