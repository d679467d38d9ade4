"""The compiled loops ask for huge pages under their large arrays (:mod:`comcore.planning.huge_pages`):
the request is made for a large array only, accepted where Linux has transparent huge pages, and
the array's memory is then backed by them; the arrays grown so keep what they held."""

import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("numba")
from numba import njit  # noqa: E402

from comcore.planning.array_heap import grown, grown_rows  # noqa: E402
from comcore.planning.huge_pages import HUGE_FROM, ask_huge  # noqa: E402

_THP = Path("/sys/kernel/mm/transparent_hugepage/enabled")
linux_thp = pytest.mark.skipif(
    not sys.platform.startswith("linux") or not _THP.exists() or "[never]" in _THP.read_text(),
    reason="transparent huge pages only on Linux, and only where they are not switched off",
)


def _huge_kb(address: int) -> int:
    """The huge-page memory (kB) of the mapping of this process that holds ``address``."""
    kb, inside = 0, False
    for line in Path("/proc/self/smaps").read_text().splitlines():
        head = line.split()[0]
        if "-" in head and not head.endswith(":"):
            lo, hi = (int(x, 16) for x in head.split("-"))
            inside = lo <= address < hi
        elif inside and head == "AnonHugePages:":
            kb = int(line.split()[1])
    return kb


def test_a_small_array_is_not_asked_for():
    assert ask_huge(np.empty(HUGE_FROM // 8 - 1, np.int64)) == 1


def test_a_large_array_is_asked_for_and_answered_on_any_system():
    a = np.empty(HUGE_FROM // 8, np.int64)
    assert ask_huge(a) in (0, -1)  # (asked: accepted, or refused where the system has none)


@njit
def _made_in_compiled_code(n, ask):  # type: ignore[no-untyped-def]
    """An array made as the loops make theirs (``malloc``, not numpy's own allocator, which asks by
    itself), asked huge pages for or not, then written."""
    a = np.empty(n, np.uint8)
    answer = ask_huge(a) if ask else 1
    a[:] = 7  # (first written after the request: its pages are made huge as they fault in)
    return a, answer


@linux_thp
def test_a_large_array_gets_huge_pages_where_linux_has_them():
    a, answer = _made_in_compiled_code(64 << 20, True)
    assert answer == 0
    assert _huge_kb(a.ctypes.data + (32 << 20)) > 0
    assert (a == 7).all()
    if "[madvise]" in _THP.read_text():  # (pages huge only on request: not asked, not given)
        b, _ = _made_in_compiled_code(64 << 20, False)
        assert _huge_kb(b.ctypes.data + (32 << 20)) == 0


def test_grown_arrays_keep_their_rows_whatever_their_size():
    for n in (10, HUGE_FROM // 8 + 3):
        a = np.arange(n, dtype=np.int64)
        g = grown(a)
        assert g.shape == (2 * n,) and (g[:n] == a).all()
        rows = np.arange(3 * n, dtype=np.int32).reshape(n, 3)
        r = grown_rows(rows, n - 1, 0)
        assert r.shape == (2 * n, 3) and (r[: n - 1] == rows[: n - 1]).all()
