"""Which file formats the figures and animations are written in, by the name given (no matplotlib
here: the command line checks a name before it plans or draws anything).

A figure is a PNG, or — for a paper or a poster, where a raster blurs — an SVG or a PDF, by the
suffix of its name (any letter case). An animation is a GIF. Any other suffix is refused, rather
than written as a PNG under the wrong name.
"""

from __future__ import annotations

from pathlib import Path

from comcore.errors import InputError

__all__ = ["FIGURE_FORMATS", "ANIMATION_FORMATS", "figure_format", "check_outputs"]

#: suffix -> matplotlib's format name
FIGURE_FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf"}
ANIMATION_FORMATS = {".gif": "gif"}


def figure_format(path: str | Path) -> str:
    """The format of a figure written to ``path`` (``png``, ``svg`` or ``pdf``); ``ValueError`` otherwise."""
    fmt = FIGURE_FORMATS.get(Path(path).suffix.lower())
    if fmt is None:
        raise ValueError(f"a figure's name must end in {', '.join(FIGURE_FORMATS)}, not {Path(path).name!r}")
    return fmt


def check_outputs(outputs: dict[str, tuple[str | Path | None, dict[str, str] | None]]) -> None:
    """Refuse (:class:`InputError` naming the option) an output whose name has the wrong suffix, or two
    options naming one file (the second would overwrite the first). ``outputs`` maps each option to
    ``(path or None, its formats by suffix or None for any)``."""
    seen: dict[Path, str] = {}
    for option, (path, formats) in outputs.items():
        if path is None:
            continue
        if formats is not None and Path(path).suffix.lower() not in formats:
            raise InputError(option, None, f"must name a {_either(list(formats))} file, not {Path(path).name!r}")
        key = Path(path).resolve()
        if key in seen:
            raise InputError(option, None, f"names the same file as {seen[key]}: {path}")
        seen[key] = option


def _either(suffixes: list[str]) -> str:
    """``.png, .svg or .pdf``."""
    return suffixes[0] if len(suffixes) == 1 else f"{', '.join(suffixes[:-1])} or {suffixes[-1]}"
