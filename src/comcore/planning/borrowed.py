"""Borrowed views of arrays for the compiled loops: the same memory, no reference counting.

numba counts the references of every array a compiled function handles: an atomic
increment when a function it calls receives the array, a decrement when that call returns.
In the space-time search's loop those counts were a fifth of its time (its helpers receive
a dozen arrays, several times an expansion). A view made by :func:`borrowed` has no owner
record, so numba's counting skips it (a test of a null pointer).

Only for an array that outlives every use of the view: an argument of the kernel that makes
the view (its caller holds the array until the kernel returns), never an array the kernel
itself allocates and might drop or reassign while the view is in use.
"""

from __future__ import annotations

from numba.core import cgutils
from numba.extending import intrinsic
from numba.np.arrayobj import make_array

__all__ = ["borrowed"]


@intrinsic
def borrowed(typingctx, array):  # type: ignore[no-untyped-def]
    """A view of ``array`` (the same type, data, shape and strides) with no owner record."""

    def codegen(context, builder, signature, args):  # type: ignore[no-untyped-def]
        source = make_array(signature.args[0])(context, builder, value=args[0])
        view = make_array(signature.return_type)(context, builder)
        view.meminfo = cgutils.get_null_value(view.meminfo.type)
        view.parent = cgutils.get_null_value(view.parent.type)
        view.nitems, view.itemsize, view.data = source.nitems, source.itemsize, source.data
        view.shape, view.strides = source.shape, source.strides
        return view._getvalue()

    return array(array), codegen
