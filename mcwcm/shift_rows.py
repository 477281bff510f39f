"""The shift's rows (eq. 14) in one compiled pass: W T(Δ) with every row scaled back to unit length.

`WCM.shift` is a 6 x 6 product and a normalisation, a few microseconds of arithmetic for hundreds
of rows; in numpy it is five calls (the product, the squares, the root, the division and T's
copy) whose overhead is several times that. This module imports numba (`mcwcm.compiled`), so
`WCM.shift` imports it at its first call.
"""

from __future__ import annotations

import numpy as np

from .compiled import FLOAT, MATRIX, kernel


@kernel(MATRIX, FLOAT, FLOAT, FLOAT)
def unit_shifted_rows(W, x, y, z):
    """W T(Δ) for Δ = (x, y, z), rows renormalised. W: Shape (k, 6), unit rows; returns Shape (k, 6).

    T(Δ) = [[I, 0], [[Δ]x, I]] (`mcwcm.wcm.moment_transfer`) makes a row [a, b] (force part a,
    moment part b) [a + b x Δ, b]. Its norm is taken from the new row itself, never from a
    polynomial in Δ (which would cancel catastrophically far away).
    """
    k = W.shape[0]
    out = np.empty((k, 6))
    for i in range(k):
        b0, b1, b2 = W[i, 3], W[i, 4], W[i, 5]
        a0 = W[i, 0] + b1 * z - b2 * y
        a1 = W[i, 1] - b0 * z + b2 * x
        a2 = W[i, 2] + b0 * y - b1 * x
        norm = np.sqrt(a0 * a0 + a1 * a1 + a2 * a2 + b0 * b0 + b1 * b1 + b2 * b2)
        out[i, 0], out[i, 1], out[i, 2] = a0 / norm, a1 / norm, a2 / norm
        out[i, 3], out[i, 4], out[i, 5] = b0 / norm, b1 / norm, b2 / norm
    return out
