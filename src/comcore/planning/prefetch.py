"""A hint to the processor that the compiled loops will soon read some memory: ``prefetch(address)``.

The space-time search of a crowd is bound by memory latency: at each expansion it reads the row
of the node it pops and probes its closed set at a place the hash makes random — in tables of
hundreds of megabytes, each read a miss of every cache. The next node to pop is mostly known an
expansion ahead (the next of the open list's run), so the search asks for its row and its
closed-set row early (``llvm.prefetch``: read, kept in every cache level) and they arrive while
the current expansion works. A hint only: it reads nothing and changes nothing, and an address
that is not read after all costs a memory read at most.
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["prefetch"]


@intrinsic
def prefetch(typingctx, address):  # type: ignore[no-untyped-def]
    """Ask for the cache line of ``address`` (an integer: ``array.ctypes.data`` plus an offset)."""
    if not isinstance(address, types.Integer):
        return None

    def codegen(context, builder, signature, args):  # type: ignore[no-untyped-def]
        i32 = ir.IntType(32)
        pointer = ir.IntType(8).as_pointer()
        hint = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(ir.VoidType(), [pointer, i32, i32, i32]), "llvm.prefetch.p0"
        )
        # (read: 0; locality: 3, kept in every level; data cache: 1)
        builder.call(
            hint, [builder.inttoptr(args[0], pointer), ir.Constant(i32, 0), ir.Constant(i32, 3), ir.Constant(i32, 1)]
        )
        return context.get_dummy_value()

    return types.void(address), codegen
