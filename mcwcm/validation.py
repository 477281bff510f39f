"""Input checks shared by contacts, queries and configuration files.

Each check raises the exception class it is given with a one-line message that names the field
and shows the value, e.g. ``contacts[2].mu must be > 0, got -0.5``.

Two rules make the checks safe on any input:

* the *structure* (nesting, lengths, element types) is checked against the expected shape before
  numpy sees the value, so a ragged list, a string or an alias-expanded document of a billion
  values is refused after looking at as many elements as the shape holds;
* values are shown with bounded representations (`show`), which never walk more than a few
  elements of a nested value nor format an integer of thousands of digits.

The common cases (a (3,) position, a (3, 3) rotation) are checked with Python floats, which costs
less than the numpy calls it replaces: building a contact stays cheaper than computing with it.
"""

from __future__ import annotations

import math
import numbers
import reprlib
import sys

import numpy as np

from .exceptions import McwcmError
from .tolerances import ROTATION_TOL

#: numpy dtype kinds accepted as real numbers: float, signed and unsigned integer (not bool 'b',
#: complex 'c', strings or objects).
_REAL_KINDS = "fiu"

#: Bounded representations for messages: a few elements of a few levels, short strings.
_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict, _REPR.maxstring, _REPR.maxother = 3, 6, 6, 4, 40, 40

#: The largest finite float: a limit that refuses only inf and NaN.
_LARGEST_FLOAT = sys.float_info.max

#: Messages are cut to this many characters of the shown value (one terminal line with its field).
SHOW_LENGTH = 80


def one_line(text: object, limit: int | None = None) -> str:
    """`text` on one line: every run of white space (newlines included) becomes one space.

    Other control characters are shown escaped. The result is cut to `limit` characters.
    """
    return _cut(_escaped(" ".join(str(text).split())), limit)


def shown_path(path: object, limit: int = 120) -> str:
    """A file name for a message: on one line, a newline or tab in it shown escaped (not folded)."""
    return _cut(_escaped(str(path)), limit)


def _escaped(s: str) -> str:
    return s if s.isprintable() else "".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in s)


def _cut(s: str, limit: int | None) -> str:
    return s if limit is None or len(s) <= limit else s[: limit - 3] + "..."


def show(value: object) -> str:
    """A short one-line representation of any value, bounded in time and length."""
    if isinstance(value, np.ndarray):
        text = np.array2string(value, precision=6, threshold=12, edgeitems=2, max_line_width=10**6)
    elif isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 256:
        text = f"an integer of about {int(value.bit_length() * 0.30103)} digits"
    else:
        try:
            text = _REPR.repr(value)
        except (ValueError, RecursionError):  # an integer beyond Python's digit limit inside a list
            text = f"a {type(value).__name__}"
    return one_line(text, SHOW_LENGTH)


def _is_real(x: object) -> bool:
    """True for a real number that is not a boolean (Python or numpy)."""
    return type(x) is float or (isinstance(x, numbers.Real) and not isinstance(x, (bool, np.bool_)))


def _structure_error(value: object, shape: tuple[int, ...], top: tuple[int, ...] | None = None) -> str | None:
    """Why `value` is not nested sequences of real numbers of exactly `shape` (None if it is).

    Walks at most prod(shape) leaves, whatever `value` holds. The reason is phrased for the
    whole value (`top`, the shape asked for at the outermost level).
    """
    top = shape if top is None else top
    if isinstance(value, np.ndarray):
        if value.shape != shape:
            return f"must have shape {top}, got an array of shape {value.shape}"
        if value.dtype.kind in _REAL_KINDS:
            return None
        if value.dtype.kind != "O":
            return f"must be real numbers of shape {top}, got {value.dtype} values"
        value = value.tolist()
    if not shape:
        return None if _is_real(value) else f"must be numbers of shape {top}"
    nested = shape != top
    if not isinstance(value, (list, tuple)):
        return f"must have shape {top}, got a ragged value" if nested else f"must be numbers of shape {top}"
    if len(value) != shape[0]:
        return f"must have shape {top}, got a ragged value" if nested else f"must have shape {top}, got {len(value)} entries"
    for item in value:
        why = _structure_error(item, shape[1:], top)
        if why is not None:
            return why
    return None


def real_array(
    value: object, shape: tuple[int, ...], field: str, error: type[McwcmError], limit: float | None = None, unit: str = ""
) -> np.ndarray:
    """A finite float array of exactly the given shape (a fresh, read-only copy).

    Args:
        value: Nested lists or tuples of numbers, or a numpy array.
        shape: The shape required.
        field: How messages name the value.
        error: The exception class to raise.
        limit: If given, every entry must satisfy |x| <= limit.
        unit: The unit of `limit` in messages, e.g. ``" m"``.
    """
    why = _structure_error(value, shape)
    if why is not None:
        raise error(f"{field} {why}: {show(value)}")
    try:
        arr = np.array(value, dtype=float)
    except OverflowError:
        raise error(f"{field} must be finite, got a number that overflows a float: {show(value)}") from None
    if not np.all(np.isfinite(arr)):
        raise error(f"{field} must be finite, got {show(arr)}")
    if limit is not None and arr.size and float(np.max(np.abs(arr))) > limit:
        raise error(f"{field} must lie within ±{limit:g}{unit} (the range mcwcm answers for, see mcwcm.limits), got {show(arr)}")
    arr.flags.writeable = False
    return arr


def row_count(value: object, field: str, error: type[McwcmError], expected: str) -> int:
    """How many rows a table of numbers has (a 2-D array or a list of rows), before its entries are checked.

    `expected` says what the rows should be, for the message, e.g. ``"rows of 6 numbers"``.
    """
    if isinstance(value, np.ndarray) and value.ndim == 2:
        return value.shape[0]
    if isinstance(value, (list, tuple)):
        return len(value)
    raise error(f"{field} must be {expected}, got {show(value)}")


def cheap_array(value: object, shape: tuple[int, ...], field: str, error: type[McwcmError]) -> np.ndarray:
    """A float array of the given shape without a copy or a finiteness check (for hot paths).

    A numpy array of real numbers of that shape passes untouched (a non-float one is converted);
    anything else goes through `real_array`, which checks it fully and raises if it must. Checking
    an array's finiteness is the caller's part, where it can be done more cheaply (on a result).
    """
    if type(value) is np.ndarray and value.shape == shape:
        if value.dtype == np.float64:
            return value
        if value.dtype.kind in _REAL_KINDS:
            return value.astype(float)
    return real_array(value, shape, field, error)


def coordinates(value: object, field: str, error: type[McwcmError], limit: float) -> np.ndarray:
    """A (3,) point within ±limit metres, as a read-only float array (the fast common case).

    Lists of Python floats and float arrays are checked with three comparisons, which also refuse
    NaN; anything else goes through `real_array` for its full check and message.
    """
    if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (3,):
        x, y, z = value.tolist()
    elif type(value) in (list, tuple) and len(value) == 3 and all(type(e) is float or type(e) is int for e in value):
        try:
            x, y, z = float(value[0]), float(value[1]), float(value[2])
        except OverflowError:
            return real_array(value, (3,), field, error, limit, " m")  # raises, naming the field
    else:
        return real_array(value, (3,), field, error, limit, " m")
    if not (-limit <= x <= limit and -limit <= y <= limit and -limit <= z <= limit):
        return real_array(value, (3,), field, error, limit, " m")  # raises, naming the field
    arr = np.array((x, y, z))
    arr.flags.writeable = False
    return arr


def real_number(value: object, field: str, error: type[McwcmError]) -> float:
    """A finite float (booleans, strings and complex numbers are refused)."""
    if not _is_real(value):
        raise error(f"{field} must be a number, got {show(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise error(f"{field} must be finite, got {show(value)}") from None
    if not math.isfinite(x):
        raise error(f"{field} must be finite, got {x!r}")
    return x


def positive_number(value: object, field: str, error: type[McwcmError], maximum: float | None = None, unit: str = "") -> float:
    """A finite float > 0 (and <= maximum, in `unit`, when one is given)."""
    x = real_number(value, field, error)
    if x <= 0:
        raise error(f"{field} must be > 0, got {x!r}")
    if maximum is not None and x > maximum:
        raise error(f"{field} must be at most {maximum:g}{unit} (the range mcwcm answers for, see mcwcm.limits), got {x:g}")
    return x


def bounded_number(value: object, field: str, error: type[McwcmError], low: float, high: float, why: str = "") -> float:
    """A finite float > 0 within [low, high]; `why` says what the range is for."""
    x = positive_number(value, field, error)
    if not low <= x <= high:
        raise error(f"{field} must lie within [{low:g}, {high:g}]{why}, got {x:g}")
    return x


def tolerance(value: object, field: str, error: type[McwcmError]) -> float:
    """A finite tolerance >= 0."""
    x = real_number(value, field, error)
    if x < 0:
        raise error(f"{field} must be >= 0, got {x!r}")
    return x


def whole_number(value: object, field: str, error: type[McwcmError], minimum: int, maximum: int | None = None) -> int:
    """An integer within [minimum, maximum] (a float like 4.0 is refused: sides are counted, not measured)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise error(f"{field} must be a whole number, got {show(value)}")
    n = int(value)
    if n < minimum:
        raise error(f"{field} must be >= {minimum}, got {show(n)}")
    if maximum is not None and n > maximum:
        raise error(f"{field} must be at most {maximum} (the range mcwcm answers for, see mcwcm.limits), got {show(n)}")
    return n


def unit_vector(value: object, field: str, error: type[McwcmError], min_norm: float) -> np.ndarray:
    """A finite (3,) vector of norm >= min_norm, normalised (read-only).

    The norm is taken after dividing by the largest entry, so a direction such as [1e300, 1e300, 0]
    normalises without overflow.
    """
    v = coordinates(value, field, error, _LARGEST_FLOAT)
    x, y, z = v.tolist()
    big = max(abs(x), abs(y), abs(z))
    if big == 0.0:
        raise error(f"{field} must be a non-zero vector, got {show(v)}")
    x, y, z = x / big, y / big, z / big
    n = math.sqrt(x * x + y * y + z * z)
    if big * n < min_norm:
        raise error(f"{field} must be a non-zero vector, got {show(v)}")
    out = np.array((x / n, y / n, z / n))
    out.flags.writeable = False
    return out


def rotation_matrix(value: object, field: str, error: type[McwcmError]) -> np.ndarray:
    """A (3, 3) rotation: orthonormal with determinant +1, within ROTATION_TOL (read-only copy).

    Checked with Python floats: the six column products and the triple product.
    """
    rows = value.tolist() if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (3, 3) else None
    if rows is None:
        rows = real_array(value, (3, 3), field, error).tolist()  # raises with the full message
    (a0, b0, c0), (a1, b1, c1), (a2, b2, c2) = rows
    if not all(map(math.isfinite, (a0, b0, c0, a1, b1, c1, a2, b2, c2))):
        raise error(f"{field} must be finite, got {show(np.array(rows))}")
    dev = max(
        abs(a0 * a0 + a1 * a1 + a2 * a2 - 1.0), abs(b0 * b0 + b1 * b1 + b2 * b2 - 1.0), abs(c0 * c0 + c1 * c1 + c2 * c2 - 1.0),
        abs(a0 * b0 + a1 * b1 + a2 * b2), abs(a0 * c0 + a1 * c1 + a2 * c2), abs(b0 * c0 + b1 * c1 + b2 * c2),
    )
    if dev > ROTATION_TOL:
        raise error(f"{field} must be orthonormal (max |R^T R - I| = {dev:.3g} > {ROTATION_TOL:g})")
    det = a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0)
    if abs(det - 1.0) > ROTATION_TOL:
        raise error(f"{field} must have determinant +1 (a rotation, not a reflection), got {det:.6g}")
    R = np.array(rows)
    R.flags.writeable = False
    return R


def text(value: object, field: str, error: type[McwcmError]) -> str:
    """A non-empty string (not only whitespace), with the message naming `field`."""
    if not isinstance(value, str) or not value.strip():
        raise error(f"{field} must be a non-empty string, got {show(value)}")
    return value


def sequence_of(value: object, kind: type, field: str, noun: str, error: type[McwcmError], maximum: int | None = None) -> tuple:
    """A non-empty tuple of `kind` items (at most `maximum`), with messages naming `field` and `noun`."""
    if isinstance(value, (str, bytes)):
        raise error(f"{field} must be an iterable of {kind.__name__}, got {show(value)}")
    try:
        items = tuple(value)
    except TypeError:
        raise error(f"{field} must be an iterable of {kind.__name__}, got {show(value)}") from None
    if not items:
        raise error(f"{field} must hold at least one {noun}, got none")
    if maximum is not None and len(items) > maximum:
        raise error(f"{field} must hold at most {maximum} {noun}s, got {len(items)}")
    for i, item in enumerate(items):
        if not isinstance(item, kind):
            raise error(f"{field}[{i}] must be a {kind.__name__}, got {type(item).__name__}")
    return items
