"""The wrench constraint matrix (WCM) and the queries on it, including the shift of eq. 14."""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass

import numpy as np

from .exceptions import InvalidWrench
from .force_cone import ForceCone
from .limits import MAX_COORDINATE, MAX_MASS
from .validation import cheap_array, coordinates, positive_number, real_array, row_count, show, tolerance, whole_number

GRAVITY = (0.0, 0.0, -9.81)
_INF = float("inf")
_FLOAT = np.dtype(np.float64)
_IDENTITY6 = np.eye(6)
_PACK_POINT = struct.Struct("=3d").pack  # three native doubles: a float64 array's buffer

#: Equality pairs (e, -e) of a user-built W must cancel to this (unit rows): what rounding of a
#: normalised row typed with 12 digits leaves, far below any real difference.
_EQUALITY_PAIR_TOL = 1e-9


def weight(mass: float, gravity=GRAVITY) -> float:
    """The robot's weight m |g|, newtons: the unit this project states contact margins in."""
    gx, gy, gz = gravity
    return mass * math.sqrt(gx * gx + gy * gy + gz * gz)


def moment_transfer(x: float, y: float, z: float) -> np.ndarray:
    """T(Δ) = [[I, 0], [[Δ]x, I]], Shape (6, 6), for Δ = (x, y, z) in metres (world frame).

    T maps a wrench with moments about p + Δ to the same wrench with moments about p, so
    W T(Δ) is a WCM written at p moved to p + Δ (eq. 14).
    """
    T = _IDENTITY6.copy()
    T[3, 1], T[3, 2], T[4, 0], T[4, 2], T[5, 0], T[5, 1] = -z, y, z, -x, -y, x
    return T


#: `mcwcm.shift_rows.unit_shifted_rows` once a shift has loaded it (it imports numba).
_unit_shifted_rows = None


def _shift_kernel():
    """Load the shift's compiled rows (the first shift in a process): `import mcwcm` stays without numba."""
    global _unit_shifted_rows
    from .shift_rows import unit_shifted_rows

    _unit_shifted_rows = unit_shifted_rows
    return unit_shifted_rows


def _canonical_rows(W: np.ndarray, n_equalities: int) -> np.ndarray:
    """[A; E; -E] of a lower-dimensional cone with E orthonormal and A's unit rows orthogonal to E.

    A row is defined only up to the equality rows; this is the form `mcwcm.cone` returns, which a
    shift (a non-orthogonal map) does not keep by itself.
    """
    k = W.shape[0]
    A = W[: k - 2 * n_equalities]
    E = np.linalg.qr(W[k - 2 * n_equalities : k - n_equalities].T)[0].T  # orthonormal, same span
    A = A - (A @ E.T) @ E
    A /= np.sqrt(np.einsum("ij,ij->i", A, A))[:, None]
    return np.vstack([A, E, -E])


@dataclass(frozen=True, eq=False)
class WCM:
    """The cone of feasible contact wrenches as W @ [F; M] >= 0.

    Attributes:
        W: Shape (k, 6), unit rows, read-only. Acts on the total contact wrench [F; M] on the robot,
            world frame, F in N and M in N m about `point`. k = 0 means every wrench is feasible.
            The last 2 * n_equalities rows are pairs (e, -e): the cone lies in the subspace e . x = 0.
            The order of the inequality rows is Qhull's and carries no meaning (compare WCMs as
            sets of rows).
        point: Shape (3,), world frame, metres: the point the moments are taken about (the CoM).
        n_equalities: Number of equality pairs at the end of W (0 when the cone is full-dimensional).
        lineality: Dimension of the largest subspace of wrenches inside the cone.
        force_cone: The first-case classification of the contacts' force generators.
    """

    W: np.ndarray
    point: np.ndarray
    n_equalities: int = 0
    lineality: int = 0
    force_cone: ForceCone | None = None

    def __post_init__(self) -> None:
        k = row_count(self.W, "W", InvalidWrench, "rows of 6 numbers, shape (k, 6)")
        W = real_array(self.W, (k, 6), "W", InvalidWrench).reshape(k, 6)
        norms = np.sqrt(np.einsum("ij,ij->i", W, W))
        if k and not float(norms.min()) > 0.0:
            raise InvalidWrench(f"W[{int(np.argmin(norms))}] is a zero row, which constrains nothing: leave it out")
        if k and not np.isfinite(norms).all():
            raise InvalidWrench("W has rows too large to normalise (their norm overflows a float)")
        W = W / norms[:, None]  # unit rows: the same cone, and margins in wrench units (a fresh array)
        n_eq = whole_number(self.n_equalities, "n_equalities", InvalidWrench, 0, 6)
        if 2 * n_eq > k:
            raise InvalidWrench(f"n_equalities = {n_eq} needs {2 * n_eq} rows at the end of W, got {k} rows")
        if n_eq and not np.allclose(W[k - 2 * n_eq : k - n_eq], -W[k - n_eq :], rtol=0.0, atol=_EQUALITY_PAIR_TOL):
            raise InvalidWrench(f"the last {2 * n_eq} rows of W must be pairs (e, -e) for n_equalities = {n_eq}")
        lineality = whole_number(self.lineality, "lineality", InvalidWrench, 0, 6)
        if self.force_cone is not None and not isinstance(self.force_cone, ForceCone):
            raise InvalidWrench(f"force_cone must be a ForceCone or None, got {type(self.force_cone).__name__}")
        W.flags.writeable = False
        d = self.__dict__  # a frozen dataclass's fields, set once here
        d["W"], d["n_equalities"], d["lineality"] = W, n_eq, lineality
        d["point"] = coordinates(self.point, "point", InvalidWrench, MAX_COORDINATE)

    @classmethod
    def _trusted(cls, W: np.ndarray, point: np.ndarray, n_equalities: int, lineality: int, force_cone: ForceCone | None) -> WCM:
        """Build without re-validating arrays this module produced itself (the shift's hot path)."""
        out = object.__new__(cls)
        W = np.ascontiguousarray(W)  # the shift's kernel takes C order (no copy when it is already)
        W.flags.writeable = False
        point.flags.writeable = False
        # what the frozen dataclass's __init__ would set, without its per-field overhead
        out.__dict__.update(W=W, point=point, n_equalities=n_equalities, lineality=lineality, force_cone=force_cone)
        return out

    @property
    def k(self) -> int:
        """Number of rows of W."""
        return self.W.shape[0]

    @property
    def dimension(self) -> int:
        """Dimension of the cone's linear span (6 unless the contacts are degenerate)."""
        return 6 - self.n_equalities

    @property
    def arbitrary_com_acceleration(self) -> bool | None:
        """The paper's first case for these contacts (None when not known)."""
        return None if self.force_cone is None else self.force_cone.arbitrary

    def shift(self, delta) -> WCM:
        """The WCM about point + delta, by eq. 14: W_delta = W [[I, 0], [[delta]x, I]], rows renormalised.

        Nothing is recomputed from the contacts: [F; M_A] = T [F; M_B] with T as above, so
        W T [F; M_B] >= 0 is the same cone written with moments about B = A + delta. The new row
        norms are taken from the shifted rows themselves (a polynomial in delta would cancel
        catastrophically far away). The rows are computed in one compiled pass
        (`mcwcm.shift_rows`), which the first shift in a process loads, with numba.

        Args:
            delta: Shape (3,), world frame, metres.

        Raises:
            InvalidWrench: delta is not finite, or moves the point outside ±MAX_COORDINATE
                (`mcwcm.limits`), where the answers are no longer guaranteed.
        """
        if type(delta) is np.ndarray and delta.dtype == _FLOAT and delta.shape == (3,):
            x, y, z = delta.tolist()
        else:
            x, y, z = cheap_array(delta, (3,), "delta", InvalidWrench).tolist()
        px, py, pz = self.point.tolist()
        px, py, pz = px + x, py + y, pz + z  # a NaN fails every comparison below
        L = MAX_COORDINATE
        if not (-L <= px <= L and -L <= py <= L and -L <= pz <= L):
            self._refuse_shift(cheap_array(delta, (3,), "delta", InvalidWrench))
        # what the WCM already knows is not checked again: W is finite with unit rows, the point
        # and delta are within bounds, so the shifted rows are finite and non-zero (T is invertible)
        n_eq = self.n_equalities
        if n_eq:
            shifted = _canonical_rows(self.W.dot(moment_transfer(x, y, z)), n_eq)
        else:
            shifted = (_unit_shifted_rows or _shift_kernel())(self.W, x, y, z)
        shifted.setflags(write=False)  # half the cost of `flags.writeable = False`
        point = np.frombuffer(_PACK_POINT(px, py, pz))  # read-only by construction, for less than np.array
        out = object.__new__(WCM)
        out.__dict__.update(W=shifted, point=point, n_equalities=n_eq, lineality=self.lineality, force_cone=self.force_cone)
        return out

    def _refuse_shift(self, d: np.ndarray) -> None:
        real_array(d, (3,), "delta", InvalidWrench)  # raises when delta itself is not finite
        raise InvalidWrench(
            f"delta moves the WCM's point to {show(self.point + d)}, outside ±{MAX_COORDINATE:g} m, where mcwcm's answers "
            f"are guaranteed (see mcwcm.limits)"
        )

    def at(self, point) -> WCM:
        """The WCM with moments about another point (world frame, metres), by `shift`."""
        p = coordinates(point, "point", InvalidWrench, MAX_COORDINATE)
        return self.shift(p - self.point)

    def margin(self, wrench) -> float:
        """The smallest row value min(W @ wrench); +inf when W has no rows.

        Rows are unit vectors, so the margin is in wrench units and is >= 0 exactly for feasible
        wrenches. It is always a number or +inf: a NaN is never passed on as an answer.

        Args:
            wrench: Shape (6,), [F; M] about `point`, world frame.

        Raises:
            InvalidWrench: the wrench is not 6 finite real numbers, or so large that a row value
                overflows.
        """
        w = cheap_array(wrench, (6,), "wrench", InvalidWrench)
        if self.W.shape[0]:
            m = float((self.W @ w).min())
            if -_INF < m < _INF:  # W is finite, so a non-finite wrench always shows up here
                return m
        real_array(w, (6,), "wrench", InvalidWrench)  # raises for a non-finite wrench
        if self.W.shape[0]:
            raise InvalidWrench(f"wrench is too large: its row values overflow a float, got {show(w)}")
        return _INF

    def contains(self, wrench, tol: float = 1e-9) -> bool:
        """True when W @ wrench >= -tol (tol in wrench units: N and N m).

        Args:
            wrench: Shape (6,), [F; M] about `point`, world frame.
            tol: Allowed violation of a row, >= 0.
        """
        if not (type(tol) is float and 0.0 <= tol < _INF):
            tol = tolerance(tol, "tol", InvalidWrench)
        if type(wrench) is np.ndarray and wrench.dtype == _FLOAT and wrench.shape == (6,) and self.W.shape[0]:
            m = float((self.W @ wrench).min())  # `margin`'s common case, inlined: one product and its minimum
            if -_INF < m < _INF:
                return m >= -tol
        return self.margin(wrench) >= -tol

    def com_acceleration_feasible(
        self,
        mass: float,
        acceleration,
        angular_momentum_rate=(0.0, 0.0, 0.0),
        gravity=GRAVITY,
        tol: float = 1e-9,
    ) -> bool:
        """Newton-Euler about `point` (eq. 1): is W [m (a - g); L_dot] >= -tol?

        Args:
            mass: Robot mass, kg, > 0.
            acceleration: Shape (3,), CoM acceleration, world frame, m/s^2.
            angular_momentum_rate: Shape (3,), rate of the angular momentum about the CoM, N m.
            gravity: Shape (3,), m/s^2.
            tol: Allowed violation of a row (N, N m).
        """
        return self.contains(self.centroidal_wrench(mass, acceleration, angular_momentum_rate, gravity), tol)

    @staticmethod
    def centroidal_wrench(mass: float, acceleration, angular_momentum_rate=(0.0, 0.0, 0.0), gravity=GRAVITY) -> np.ndarray:
        """The contact wrench [m (a - g); L_dot] that a CoM motion needs (eq. 1). Shape (6,)."""
        m = positive_number(mass, "mass", InvalidWrench, MAX_MASS, " kg")
        a = real_array(acceleration, (3,), "acceleration", InvalidWrench)
        ldot = real_array(angular_momentum_rate, (3,), "angular_momentum_rate", InvalidWrench)
        g = real_array(gravity, (3,), "gravity", InvalidWrench)
        out = np.concatenate([m * (a - g), ldot])
        if not np.isfinite(out).all():
            raise InvalidWrench(f"mass {m:g} kg times acceleration {show(a)} m/s^2 overflows a float")
        return out

    def __repr__(self) -> str:
        point = np.array2string(self.point, precision=4)
        return f"WCM(k={self.k}, point={point}, dimension={self.dimension}, lineality={self.lineality})"
