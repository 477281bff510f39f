"""Input checks shared by contacts, queries and configuration files.

Each check raises the exception class it is given with a message that names the field and shows
the value, e.g. ``contacts[2].mu must be > 0, got -0.5``.
"""

from __future__ import annotations

import numbers

import numpy as np

from .exceptions import McwcmError
from .tolerances import ROTATION_TOL


def _show(value: object) -> str:
    text = np.array2string(value, precision=6) if isinstance(value, np.ndarray) else repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def real_array(value: object, shape: tuple[int, ...], field: str, error: type[McwcmError]) -> np.ndarray:
    """A finite float array of exactly the given shape (a fresh, read-only copy)."""
    if isinstance(value, (str, bytes, bool, np.bool_)):
        raise error(f"{field} must be numbers of shape {shape}, got {_show(value)}")
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise error(f"{field} must be numbers of shape {shape}, got {_show(value)}") from None
    if arr.shape != shape:
        raise error(f"{field} must have shape {shape}, got shape {arr.shape}: {_show(value)}")
    if not np.all(np.isfinite(arr)):
        raise error(f"{field} must be finite, got {_show(arr)}")
    arr.flags.writeable = False
    return arr


def cheap_array(value: object, shape: tuple[int, ...], field: str, error: type[McwcmError]) -> np.ndarray:
    """A float array of the given shape without a copy or a finiteness check (for hot paths).

    Anything that is not numbers of that shape gets `real_array`'s message; checking finiteness is
    the caller's part, where it can be done more cheaply (e.g. on a result).
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.shape != shape:
        return real_array(value, shape, field, error)
    return arr


def real_number(value: object, field: str, error: type[McwcmError]) -> float:
    """A finite float (booleans and strings are refused)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise error(f"{field} must be a number, got {_show(value)}")
    x = float(value)
    if not np.isfinite(x):
        raise error(f"{field} must be finite, got {x!r}")
    return x


def positive_number(value: object, field: str, error: type[McwcmError]) -> float:
    """A finite float > 0."""
    x = real_number(value, field, error)
    if x <= 0:
        raise error(f"{field} must be > 0, got {x!r}")
    return x


def whole_number(value: object, field: str, error: type[McwcmError], minimum: int) -> int:
    """An integer >= minimum (a float like 4.0 is refused: sides are counted, not measured)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise error(f"{field} must be a whole number, got {_show(value)}")
    n = int(value)
    if n < minimum:
        raise error(f"{field} must be >= {minimum}, got {n}")
    return n


def unit_vector(value: object, field: str, error: type[McwcmError], min_norm: float) -> np.ndarray:
    """A finite (3,) vector of norm >= min_norm, normalised."""
    v = real_array(value, (3,), field, error)
    n = float(np.linalg.norm(v))
    if n < min_norm:
        raise error(f"{field} must be a non-zero vector, got {_show(v)}")
    out = v / n
    out.flags.writeable = False
    return out


def rotation_matrix(value: object, field: str, error: type[McwcmError]) -> np.ndarray:
    """A (3, 3) rotation: orthonormal with determinant +1, within ROTATION_TOL."""
    R = real_array(value, (3, 3), field, error)
    dev = float(np.max(np.abs(R.T @ R - np.eye(3))))
    if dev > ROTATION_TOL:
        raise error(f"{field} must be orthonormal (max |R^T R - I| = {dev:.3g} > {ROTATION_TOL:g})")
    det = float(np.linalg.det(R))
    if abs(det - 1.0) > ROTATION_TOL:
        raise error(f"{field} must have determinant +1 (a rotation, not a reflection), got {det:.6g}")
    return R


def sequence_of(value: object, kind: type, field: str, noun: str, error: type[McwcmError]) -> tuple:
    """A non-empty tuple of `kind` items, with messages naming `field` (and `noun` for one item)."""
    try:
        items = tuple(value)
    except TypeError:
        raise error(f"{field} must be an iterable of {kind.__name__}, got {value!r}") from None
    if not items:
        raise error(f"{field} must hold at least one {noun}, got none")
    for i, item in enumerate(items):
        if not isinstance(item, kind):
            raise error(f"{field}[{i}] must be a {kind.__name__}, got {type(item).__name__}")
    return items
