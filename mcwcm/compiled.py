"""mcwcm's compiled kernels: numba's nopython mode, typed up front, cached on disk.

Small array code (a control tick's hundred operations, Wolfe's corral steps, a shift's rows) costs
in numpy mostly the calls' overhead: about a microsecond each, more than the arithmetic. A kernel
made with `kernel` does such fixed arithmetic in one call.

Each kernel is compiled for the argument types it is declared with, when its module is first
imported, and cached next to its source: a process after the first loads it in milliseconds, and
no call ever compiles (a first call with other types raises TypeError rather than stopping a robot
for a compilation). Matrices and vectors are C-contiguous float64 (the callers make them so: a
contiguous slice of a vector is one), except `ANY_MATRIX` and `ANY_VECTOR` for small blocks that
are views (a frame's rotation in its placement); inputs are declared read-only, which also accepts
writable arrays.

Importing this module imports numba (about half a second): the core's modules that use it
(`mcwcm.min_norm`, `mcwcm.shift_rows`) are imported where they are first needed, so that
`import mcwcm` and the command line stay quick.
"""

from __future__ import annotations

import functools
import os
import sys

import numba
from numba import types

#: float64 and int64 scalars.
FLOAT, INT = types.float64, types.int64
#: A vector the kernel reads, one it writes, a matrix it reads, and a vector of indices.
VECTOR = types.Array(FLOAT, 1, "C", readonly=True)
OUT_VECTOR = types.Array(FLOAT, 1, "C")
MATRIX = types.Array(FLOAT, 2, "C", readonly=True)
INDICES = types.Array(INT, 1, "C", readonly=True)
#: A matrix of any strides (a view), for small blocks where a copy would cost more than the strides.
ANY_MATRIX = types.Array(FLOAT, 2, "A", readonly=True)
#: A vector of any stride (a column of a placement's matrix).
ANY_VECTOR = types.Array(FLOAT, 1, "A", readonly=True)


def kernel(*argument_types):
    """numba.njit for these argument types, the return type inferred: nopython, cached, no fastmath.

    Without fastmath the kernels' floating-point results are IEEE's, as numpy's are. As with
    numba.njit(signatures): compiled (or loaded from the cache) now, and a call with other types
    raises TypeError. A process that finds a kernel not yet cached says once, on stderr, that it
    compiles them (`COMPILING`): a first run's pause then has a reason.
    """

    def compiled(function):
        dispatcher = numba.njit(cache=True, nogil=True)(function)
        if not _in_cache(dispatcher):
            _announce()
        dispatcher.compile(argument_types)
        dispatcher.disable_compile()
        return dispatcher

    return compiled


def helper(function):
    """A function the kernels call (not Python): compiled, and cached, with the first kernel that calls it.

    nopython and no fastmath, as `kernel`'s; its types are the caller's, so it has no signature.
    """
    return numba.njit(cache=True, nogil=True)(function)


#: What a process says before it compiles the kernels (once per installation, or after a change).
COMPILING = "mcwcm: compiling its kernels with numba (once per installation; about half a minute)"


def _in_cache(dispatcher) -> bool:
    """Whether numba has an index for this kernel on disk (numba's own layout; True when it cannot tell)."""
    try:
        return os.path.exists(dispatcher._cache._cache_file._index_path)
    except AttributeError:  # pragma: no cover - another numba's private layout: say nothing
        return True


@functools.cache
def _announce() -> None:
    print(COMPILING, file=sys.stderr, flush=True)
