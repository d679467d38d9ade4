"""Huge pages for the compiled loops' large arrays: ``ask_huge(array)``, on an array just made.

A crowd's last-resort search works in arrays of hundreds of megabytes — its nodes, its closed
set, its bits — and reads them at places the search order makes random, one read waiting for
the one before (a node popped, then its row, then its key's bits). At 4 KB a page each such
read also misses the processor's page-table caches. Arrays that numpy makes are backed by
2 MB pages where Linux gives them on request (``madvise``; numpy asks for large ones), but the
ones made inside compiled code come from ``malloc``, and are not: measured here, a chain of
dependent reads over 200 MB took 350 ns a read on those, 210 ns on huge pages.

So the loops ask for them (``madvise(MADV_HUGEPAGE)``) on each array of :data:`HUGE_FROM` bytes or
more right after making it, before its memory is first written. A hint only: the system may
refuse it (no effect, nothing changes), and the answers are the same either way. Elsewhere than
Linux it does nothing.
"""

from __future__ import annotations

import mmap
import sys

from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["ask_huge", "HUGE_FROM"]

#: Arrays of at least this many bytes are asked huge pages for (two of them: 4 MB).
HUGE_FROM = 1 << 22
_PAGE = 4096
_MADV_HUGEPAGE = getattr(mmap, "MADV_HUGEPAGE", None)  # (Linux only)
_ASKED = sys.platform.startswith("linux") and _MADV_HUGEPAGE is not None


@intrinsic
def _advise(typingctx, address, length):  # type: ignore[no-untyped-def]
    """``madvise(address, length, MADV_HUGEPAGE)`` (0, or -1 if refused); elsewhere than Linux, 0."""
    if not (isinstance(address, types.Integer) and isinstance(length, types.Integer)):
        return None

    def codegen(context, builder, signature, args):  # type: ignore[no-untyped-def]
        i64, i32 = ir.IntType(64), ir.IntType(32)
        if not _ASKED:
            return ir.Constant(i64, 0)
        pointer = ir.IntType(8).as_pointer()
        advise = cgutils.get_or_insert_function(builder.module, ir.FunctionType(i32, [pointer, i64, i32]), "madvise")
        start = builder.inttoptr(args[0], pointer)
        answer = builder.call(advise, [start, builder.zext(args[1], i64), ir.Constant(i32, _MADV_HUGEPAGE)])
        return builder.sext(answer, i64)

    return types.int64(address, length), codegen


@njit(cache=True, inline="always")
def ask_huge(a):  # type: ignore[no-untyped-def]
    """Ask for huge pages under array ``a`` if it is large (:data:`HUGE_FROM`): the whole pages inside
    it. Returns ``madvise``'s answer (0: asked; -1: refused) or 1 (not asked: a small array)."""
    if a.nbytes < HUGE_FROM:
        return 1
    address = a.ctypes.data
    start = (address + _PAGE - 1) & ~(_PAGE - 1)
    end = (address + a.nbytes) & ~(_PAGE - 1)
    return _advise(start, end - start)
