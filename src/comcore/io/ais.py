"""AIS traffic: NMEA and CSV recordings read into reports, and turned into scenarios.

NMEA ``!AIVDM``/``!AIVDO`` sentences (any talker: ``!BSVDM``, ``!ABVDM``, ...) are
decoded by pyais (multi-sentence messages reassembled); a timestamp comes from a
preceding ``$PGHP`` line (Gatehouse) or an NMEA 4 tag block (``\\c:<unix time>*hh\\``).
CSV recordings are read by column name:
MarineCadastre's ``MMSI, BaseDateTime, LAT, LON, SOG, COG, Heading`` and the common
variants (``Timestamp``/``DateTime``, ``Latitude``/``Longitude``, ...).
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

from comcore.errors import InputError, MissingExtraError

__all__ = ["AisReport", "read_reports", "parse_time", "NOT_UNDER_WAY_STATUS"]

POSITION_TYPES = {1, 2, 3, 18, 19, 27}
#: Any talker: AI (mobile station), BS (base station), AB, SS, ... and VDO (own ship).
_VDM = re.compile(r"^!..VD[MO],")
#: Navigational status codes of a vessel that is not under way: at anchor, moored, aground.
NOT_UNDER_WAY_STATUS = {1, 5, 6}


@dataclass(frozen=True)
class AisReport:
    """One position report. Unavailable values are kept as AIS sends them (lat 91, lon 181,
    SOG 102.3, COG 360, heading 511); ``time`` is ``None`` when the recording has none."""

    mmsi: str
    time: datetime | None
    lat: float
    lon: float
    sog: float | None  # knots
    cog: float | None  # degrees
    heading: float | None  # degrees
    status: int | None
    source: str


def parse_time(text: str) -> datetime:
    """ISO 8601 (``2010-06-11T11:46:11``, a space for the ``T``, optional ``Z``), DMA's
    ``11/06/2010 11:46:11``, or Unix seconds; naive times are taken as UTC."""
    t = text.strip()
    try:
        if re.fullmatch(r"\d+(\.\d+)?", t):
            value = float(t)
            return datetime.fromtimestamp(value / 1000 if value > 1e11 else value, tz=UTC)
        if re.fullmatch(r"\d{2}/\d{2}/\d{4} \d{2}:\d{2}:\d{2}", t):
            dt = datetime.strptime(t, "%d/%m/%Y %H:%M:%S")
        else:
            dt = datetime.fromisoformat(t.replace("Z", "+00:00"))
    except (ValueError, OverflowError):
        raise ValueError(f"not a time: {text!r}") from None
    return dt if dt.tzinfo else dt.replace(tzinfo=UTC)


def read_reports(paths: Iterable[str | Path]) -> tuple[list[AisReport], dict[str, int]]:
    """All position reports in the files, and counts of what could not be read."""
    reports: list[AisReport] = []
    skipped: dict[str, int] = {}
    for p in paths:
        path = Path(p)
        try:
            text = path.read_text(encoding="utf-8", errors="replace")
        except FileNotFoundError:
            raise InputError(str(path), None, "no such file") from None
        except OSError as exc:
            raise InputError(str(path), None, f"cannot be read: {exc.strerror}") from None
        lines = text.splitlines()
        first = next((ln for ln in lines if ln.strip()), "")
        if first.startswith(("!", "$", "\\")):
            reports.extend(_nmea(lines, str(path), skipped))
        else:
            reports.extend(_csv(lines, str(path), skipped))
    return reports, skipped


def _nmea(lines: list[str], source: str, skipped: dict[str, int]) -> Iterator[AisReport]:
    try:
        from pyais import decode
    except ImportError:
        raise MissingExtraError("reading NMEA needs pyais: pip install 'comcore[ais]'") from None

    when: datetime | None = None
    parts: dict[tuple[str, str], list[str]] = {}
    for raw in lines:
        line = raw.strip()
        if not line:
            continue
        if line.startswith("$PGHP"):
            when = _pghp(line) or when
            continue
        if line.startswith("\\"):
            m = re.match(r"\\([^\\]*)\\(.*)", line)
            if not m:
                skipped["malformed lines"] = skipped.get("malformed lines", 0) + 1
                continue
            when = _tag_time(m.group(1)) or when
            line = m.group(2)
        if not _VDM.match(line):
            skipped["other sentences"] = skipped.get("other sentences", 0) + 1
            continue
        fields = line.split(",")
        try:
            count, number = int(fields[1]), int(fields[2])
        except (IndexError, ValueError):
            skipped["malformed lines"] = skipped.get("malformed lines", 0) + 1
            continue
        key = (fields[3], fields[4] if len(fields) > 4 else "")
        if count > 1:
            parts.setdefault(key, []).append(line)
            if number < count:
                continue
            frags = parts.pop(key)
        else:
            frags = [line]
        try:
            msg = decode(*frags)
        except Exception:  # noqa: BLE001 - pyais raises many kinds for one bad sentence
            skipped["undecodable messages"] = skipped.get("undecodable messages", 0) + 1
            continue
        if msg.msg_type not in POSITION_TYPES:
            skipped["not position reports"] = skipped.get("not position reports", 0) + 1
            continue
        status = getattr(msg, "status", None)
        yield AisReport(
            str(msg.mmsi),
            when,
            float(msg.lat),
            float(msg.lon),
            _num(getattr(msg, "speed", None)),
            _num(getattr(msg, "course", None)),
            _num(getattr(msg, "heading", None)),
            None if status is None else int(status),
            source,
        )


def _num(v: object) -> float | None:
    return None if v is None else float(v)  # type: ignore[arg-type]


def _pghp(line: str) -> datetime | None:
    f = line.split("*")[0].split(",")
    try:
        y, mo, d, h, mi, s, ms = (int(x) for x in f[2:9])
        return datetime(y, mo, d, h, mi, s, ms * 1000, tzinfo=UTC)
    except (ValueError, IndexError):
        return None


def _tag_time(block: str) -> datetime | None:
    for item in block.split("*")[0].split(","):
        if item.startswith("c:"):
            try:
                return parse_time(item[2:])
            except ValueError:
                return None
    return None


_ALIASES = {
    "mmsi": ("mmsi",),
    "time": ("basedatetime", "timestamp", "# timestamp", "datetime", "time", "date time", "received"),
    "lat": ("lat", "latitude"),
    "lon": ("lon", "long", "longitude"),
    "sog": ("sog", "speed", "speed over ground"),
    "cog": ("cog", "course", "course over ground"),
    "heading": ("heading", "true heading", "trueheading"),
    "status": ("status", "navigational status", "navstatus", "nav_status"),
}


def _csv(lines: list[str], source: str, skipped: dict[str, int]) -> Iterator[AisReport]:
    reader = csv.reader(lines)
    try:
        header = [h.strip().lower() for h in next(reader)]
    except StopIteration:
        raise InputError(source, None, "the file is empty") from None
    cols = {}
    for key, names in _ALIASES.items():
        for n in names:
            if n in header:
                cols[key] = header.index(n)
                break
    named = ", ".join(header)
    if "\ufffd" in named or not named.isprintable():  # (bytes that are not text, or control characters)
        raise InputError(source, None, "not an AIS file: neither NMEA sentences (lines of !AIVDM…) nor a CSV of text")
    for need in ("mmsi", "lat", "lon"):
        if need not in cols:
            shown = named if len(named) <= 200 else named[:200] + "…"
            raise InputError(source, need, f"no {need.upper()} column (columns: {shown})")
    for row in reader:
        if not row or all(not c.strip() for c in row):
            continue
        try:
            get = {k: row[i].strip() for k, i in cols.items()}
            when = parse_time(get["time"]) if get.get("time") else None
            yield AisReport(
                get["mmsi"],
                when,
                float(get["lat"]),
                float(get["lon"]),
                _opt(get.get("sog")),
                _opt(get.get("cog")),
                _opt(get.get("heading")),
                _status(get.get("status")),
                source,
            )
        except (ValueError, IndexError):
            skipped["unreadable rows"] = skipped.get("unreadable rows", 0) + 1


def _opt(text: str | None) -> float | None:
    if text is None or text == "" or text.lower() in ("nan", "none", "null"):
        return None
    v = float(text)
    return v if math.isfinite(v) else None


def _status(text: str | None) -> int | None:
    if not text:
        return None
    try:
        return int(float(text))
    except ValueError:
        low = text.lower()
        return 1 if "anchor" in low else 5 if "moored" in low else 6 if "aground" in low else None
