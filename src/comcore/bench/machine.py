"""What a bench run ran on, said with its results: a figure is only comparable with another run's
on the same processor and the same versions. (Session 28 found pymapf's pure-Python ``lacam`` 1.5 ×
quicker than in the runs before it, on the same instance with the same plan, while comcore's compiled
loops were 1.2 × quicker: the ratio the issue's headline target reads moved with the machine.)"""

from __future__ import annotations

import os
import platform
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

__all__ = ["machine", "processor"]

#: The packages whose versions a run's times depend on (comcore's compiled loops, the peers).
PACKAGES = ("numpy", "numba", "pymapf")


def processor(cpuinfo: Path = Path("/proc/cpuinfo")) -> str:
    """The processor's model name (Linux: the first ``model name`` of ``cpuinfo``), else what
    :mod:`platform` knows of it."""
    try:
        for line in cpuinfo.read_text(errors="replace").splitlines():
            key, sep, value = line.partition(":")
            if sep and key.strip() == "model name" and value.strip():
                return value.strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown processor"


def _version(name: str) -> str:
    try:
        return version(name)
    except PackageNotFoundError:
        return "not installed"


def machine() -> str:
    """One line: the processor, its cores, Python and the versions of :data:`PACKAGES`."""
    packages = ", ".join(f"{name} {_version(name)}" for name in PACKAGES)
    return f"{processor()}, {os.cpu_count()} cores; Python {platform.python_version()}; {packages}"
