"""The wrench constraint matrix (WCM) and the queries on it, including the shift of eq. 14."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .exceptions import InvalidWrench
from .force_cone import ForceCone
from .validation import cheap_array, positive_number, real_array

GRAVITY = (0.0, 0.0, -9.81)
_INF = float("inf")
_IDENTITY6 = np.eye(6)


def moment_transfer(x: float, y: float, z: float) -> np.ndarray:
    """T(Δ) = [[I, 0], [[Δ]x, I]], Shape (6, 6), for Δ = (x, y, z) in metres (world frame).

    T maps a wrench with moments about p + Δ to the same wrench with moments about p, so
    W T(Δ) is a WCM written at p moved to p + Δ (eq. 14).
    """
    T = _IDENTITY6.copy()
    T[3, 1], T[3, 2], T[4, 0], T[4, 2], T[5, 0], T[5, 1] = -z, y, z, -x, -y, x
    return T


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
        W = np.asarray(self.W, dtype=float)
        if W.ndim != 2 or W.shape[1] != 6:
            raise InvalidWrench(f"W must have shape (k, 6), got shape {W.shape}")
        W = real_array(W, W.shape, "W", InvalidWrench)
        object.__setattr__(self, "W", W)
        object.__setattr__(self, "point", real_array(self.point, (3,), "point", InvalidWrench))

    @classmethod
    def _trusted(cls, W: np.ndarray, point: np.ndarray, n_equalities: int, lineality: int, force_cone: ForceCone | None) -> WCM:
        """Build without re-validating arrays this module produced itself (the shift's hot path)."""
        out = object.__new__(cls)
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
        norms are a quadratic polynomial in delta whose coefficients are computed once per WCM
        (`_row_norm_coefficients`), so a shift is two small matrix products.

        Args:
            delta: Shape (3,), world frame, metres.
        """
        d = cheap_array(delta, (3,), "delta", InvalidWrench)
        x, y, z = d.tolist()
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
            real_array(delta, (3,), "delta", InvalidWrench)  # raises, naming the field
        T = moment_transfer(x, y, z)
        monomials = np.array([1.0, x, y, z, x * x + y * y + z * z, x * x, y * y, z * z, x * y, x * z, y * z])
        norms = self._row_norm_coefficients() @ monomials
        np.sqrt(norms, out=norms)
        shifted = self.W @ T
        shifted /= norms[:, None]
        return WCM._trusted(shifted, self.point + d, self.n_equalities, self.lineality, self.force_cone)

    def _row_norm_coefficients(self) -> np.ndarray:
        """C with |row_i of W T(delta)|^2 = C[i] . monomials(delta). Shape (k, 11), cached.

        For a row (f, m): f' = f + m x delta, so |f'|^2 + |m|^2 = |f|^2 + |m|^2 + 2 (f x m) . delta
        + |m|^2 |delta|^2 - (m . delta)^2.
        """
        cached = self.__dict__.get("_norm_coefficients")
        if cached is None:
            f, m = self.W[:, :3], self.W[:, 3:]
            fxm = np.cross(f, m)
            mm = np.einsum("ij,ij->i", m, m)
            ff = np.einsum("ij,ij->i", f, f)
            mx, my, mz = m.T
            cached = np.column_stack(
                [ff + mm, 2.0 * fxm, mm, -mx * mx, -my * my, -mz * mz, -2 * mx * my, -2 * mx * mz, -2 * my * mz]
            )
            object.__setattr__(self, "_norm_coefficients", cached)
        return cached

    def at(self, point) -> WCM:
        """The WCM with moments about another point (world frame, metres), by `shift`."""
        p = real_array(point, (3,), "point", InvalidWrench)
        return self.shift(p - self.point)

    def margin(self, wrench) -> float:
        """The smallest row value min(W @ wrench); +inf when W has no rows.

        Rows are unit vectors, so the margin is in wrench units and is >= 0 exactly for feasible
        wrenches.

        Args:
            wrench: Shape (6,), [F; M] about `point`, world frame.

        Raises:
            InvalidWrench: the wrench is not 6 finite numbers.
        """
        w = cheap_array(wrench, (6,), "wrench", InvalidWrench)
        if self.W.shape[0]:
            m = float((self.W @ w).min())
            if -_INF < m < _INF:  # W is finite, so a non-finite wrench always shows up here
                return m
        real_array(w, (6,), "wrench", InvalidWrench)  # raises for a non-finite wrench
        return _INF

    def contains(self, wrench, tol: float = 1e-9) -> bool:
        """True when W @ wrench >= -tol (tol in wrench units: N and N m).

        Args:
            wrench: Shape (6,), [F; M] about `point`, world frame.
            tol: Allowed violation of a row, >= 0.
        """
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
        m = positive_number(mass, "mass", InvalidWrench)
        a = real_array(acceleration, (3,), "acceleration", InvalidWrench)
        ldot = real_array(angular_momentum_rate, (3,), "angular_momentum_rate", InvalidWrench)
        g = real_array(gravity, (3,), "gravity", InvalidWrench)
        return np.concatenate([m * (a - g), ldot])

    def __repr__(self) -> str:
        point = np.array2string(self.point, precision=4)
        return f"WCM(k={self.k}, point={point}, dimension={self.dimension}, lineality={self.lineality})"
