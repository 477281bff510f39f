"""The controller's compiled kernels: `mcwcm.compiled`'s `kernel` and types, and the kernels' shared pieces.

A control tick is some hundred small array operations; the kernels made with `kernel` do a tick's
fixed arithmetic (the KKT certification, the force split and its checks, the normal equations, the
joint bounds, the PD feedback) in one call each. How they are compiled and cached, and what their
argument types mean: `mcwcm.compiled`.
"""

from __future__ import annotations

from mcwcm.compiled import ANY_MATRIX, ANY_VECTOR, COMPILING, FLOAT, INDICES, INT, MATRIX, OUT_VECTOR, VECTOR, kernel

__all__ = ["ANY_MATRIX", "ANY_VECTOR", "COMPILING", "FLOAT", "INDICES", "INT", "MATRIX", "OUT_VECTOR", "VECTOR", "cross", "kernel"]


@kernel(FLOAT, FLOAT, FLOAT, FLOAT, FLOAT, FLOAT)
def cross(ax, ay, az, bx, by, bz):
    """The cross product a x b of two 3-vectors from their components: the kernels' moment transfers ([Δ]x F) in one place."""
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
