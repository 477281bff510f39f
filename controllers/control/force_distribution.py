"""Contact forces inside every friction pyramid that add up to a given wrench.

Given a contact set and a wrench w = [F; M] (moments about `point`), find one force f_i per
contact with
    Σ f_i = F,   Σ (p_i - point) x f_i = M,   a_ij · f_i >= 0 for every face j of pyramid i,
minimising Σ_i |f_i|²: the least total squared force, which spreads the load over the contacts
instead of loading one and leaving others idle (and keeps internal squeezing forces, which do
nothing for the motion, as small as the pyramids allow). The objective is the identity, so the
problem is strictly convex and well conditioned whatever the geometry.

The equalities are taken on an orthonormal basis of their range when the contacts are degenerate
(coplanar or collinear contacts make it rank-deficient), so a w in the cone is always feasible.
quadprog solves the QP (dual active set, on the pyramid edges' weights, see `_solve`).

A `ForceDistributor` serves many wrenches of one contact set, as a control loop does: it keeps the
faces that were active at the last answer, whose KKT system makes the forces a linear map of the
wrench (built once per active set), and accepts that map's result only when it meets every KKT
condition (so it is the optimum exactly); otherwise quadprog runs. If w lies outside the cone by
more than rounding, the nearest non-negative combination of the pyramid edges (NNLS) is returned
with status ``"nearest"`` and its residual: the caller decides.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.optimize import nnls

from mcwcm.contact_set import ContactSet
from mcwcm.exceptions import InvalidWrench
from mcwcm.linalg import cross3, skew
from mcwcm.validation import real_array

from ..compiled import MATRIX, VECTOR, kernel
from ..solvers import INFINITY, Problem, QuadprogForm

#: ε of the edge-weight form's objective (quadprog's cold solve), relative to the force term.
EDGE_DAMPING = 1e-9
#: Singular values of the equality matrix below this (relative) span nothing.
RANGE_RTOL = 1e-10
#: The answer's residual |Σ wrench - w| accepted as exact, relative to 1 + |w|.
RESIDUAL_TOL = 1e-9
#: A face value a · f above -PYRAMID_FACE_TOL (1 + |f|) counts as inside the pyramid (rounding); a face
#: at most this far from zero is active. Likewise for the active faces' multipliers.
PYRAMID_FACE_TOL = 1e-10


def pyramid_faces(contact) -> np.ndarray:
    """Shape (m, 3): inward normals of the faces of a contact's pyramid (world frame), unit rows.

    Face j is spanned by edges j and j + 1; a force f is inside the pyramid iff faces @ f >= 0.
    """
    E = contact.force_generators().T  # Shape (m, 3), in order around the normal
    faces = np.cross(E, np.roll(E, -1, axis=0))
    faces *= np.sign(faces @ contact.normal)[:, None]
    return faces / np.linalg.norm(faces, axis=1, keepdims=True)


def stacked_pyramid_faces(contact_set: ContactSet) -> tuple[np.ndarray, np.ndarray]:
    """Every pyramid's faces on the stacked contact forces: (F Shape (faces, 3n), owner Shape (faces,)).

    F f >= 0 exactly when every force f_i (f = [f_1; ...; f_n], world frame) is in its pyramid;
    owner[j] is the contact face j belongs to.
    """
    faces = [pyramid_faces(c) for c in contact_set]
    F = np.zeros((sum(f.shape[0] for f in faces), 3 * len(faces)))
    r = 0
    for i, f in enumerate(faces):
        F[r:r + f.shape[0], 3 * i:3 * i + 3] = f
        r += f.shape[0]
    return F, np.repeat(np.arange(len(faces)), [f.shape[0] for f in faces])


@dataclass(frozen=True, eq=False)
class ForceDistribution:
    """Contact forces for one wrench.

    Attributes:
        forces: Shape (n, 3), world frame, newtons: the force at each contact, in its order.
        status: ``"ok"`` (the wrench is met to RESIDUAL_TOL) or ``"nearest"`` (it is not in the
            cone: the forces give the nearest wrench the contacts can make).
        residual: |Σ wrench of the forces - w|, newtons and newton metres.
        contact_set: The contacts.
    """

    forces: np.ndarray
    status: str
    residual: float
    contact_set: ContactSet

    @cached_property
    def alpha(self) -> np.ndarray:
        """Shape (N,): the forces as weights (>= 0) of the pyramid edges, contact by contact."""
        U, owner = self.contact_set.force_generators(), self.contact_set.generator_owner
        alpha = np.zeros(U.shape[1])
        for i, f in enumerate(self.forces):
            idx = np.flatnonzero(owner == i)
            alpha[idx] = nnls(U[:, idx], f)[0]
        return alpha


def distribute(contact_set: ContactSet, wrench, point) -> ForceDistribution:
    """Distribute `wrench` (Shape (6,), [F; M] with M about `point`) over the contacts."""
    return ForceDistributor(contact_set).distribute(wrench, point)


class ForceDistributor:
    """`distribute` for one contact set, many wrenches (see the module docstring).

    Every wrench is first moved to one fixed moment point, the contacts' centroid: the problem
    is the same (the same forces make w about the caller's point and the moved w about the
    centroid), and its matrices no longer depend on the caller's point, so they are built here
    once, and an active set's solution map is built once when it is first met.

    Args:
        contact_set: The contacts.

    Attributes:
        point: Shape (3,), world frame: the moment point the problem is posed about.
    """

    def __init__(self, contact_set: ContactSet) -> None:
        self.contact_set = contact_set
        contacts = list(contact_set)
        n = len(contacts)
        P = np.array([c.position for c in contacts])
        self.point = P.mean(axis=0)  # lever arms no longer than the contacts' spread keep A well scaled
        self._sum = np.tile(np.eye(3), n)  # Shape (3, 3n): Σ f_i
        self._moment0 = np.hstack([skew(p) for p in P])  # Σ p_i x f_i, about the world origin, Shape (3, 3n)
        self._faces, self._face_owner = stacked_pyramid_faces(contact_set)
        self._edge_owner = contact_set.generator_owner
        self._A = self.equalities(self.point)  # Shape (6, 3n), fixed
        s = np.linalg.svd(self._A, compute_uv=False)
        self._full_rank = bool(s[-1] > RANGE_RTOL * s[0])
        self._E = _edges_as_forces(contact_set)
        self._G = self._A @ self._E  # [Υ; Γ] about `point`, Shape (6, N)
        N = self._G.shape[1]
        if self._full_rank:
            self._range = None
            A_eq = self._G
        else:  # degenerate contacts: the equalities on an orthonormal basis Q of the range of G
            Uq, sg, _ = np.linalg.svd(self._G, full_matrices=False)
            self._range = Uq[:, sg > RANGE_RTOL * sg[0]]  # Shape (6, r)
            A_eq = self._range.T @ self._G
        self._edge_scale = np.linalg.norm(self._G, axis=0)
        self._G_scaled = self._G / self._edge_scale
        H = self._E.T @ self._E  # Σ_i |f_i|² = αᵀ Eᵀ E α
        H_alpha = H + EDGE_DAMPING * np.trace(H) / H.shape[0] * np.eye(H.shape[0])
        # the equalities (b set per wrench), then α >= 0: quadprog's rows in that order, built once
        self._qp = QuadprogForm.of(Problem(H_alpha, np.zeros(N), A_eq, np.zeros(A_eq.shape[0]), l_box=np.zeros(N),
                                           u_box=np.full(N, INFINITY)))
        self._active: _ActiveSet | None = None  # the last answer's active set

    def equalities(self, point: np.ndarray) -> np.ndarray:
        """Shape (6, 3n): the wrench of the forces (stacked) about `point`."""
        A = np.empty((6, self._sum.shape[1]))
        A[:3] = self._sum
        x, y, z = point
        # Σ (p_i - point) x f_i = Σ p_i x f_i - point x Σ f_i
        A[3] = self._moment0[0] - (y * self._sum[2] - z * self._sum[1])
        A[4] = self._moment0[1] - (z * self._sum[0] - x * self._sum[2])
        A[5] = self._moment0[2] - (x * self._sum[1] - y * self._sum[0])
        return A

    def distribute(self, wrench, point) -> ForceDistribution:
        """Distribute `wrench` (Shape (6,), [F; M] with M about `point`) over the contacts."""
        return self.distribute_checked(real_array(wrench, (6,), "wrench", InvalidWrench),
                                       real_array(point, (3,), "point", InvalidWrench))

    def distribute_checked(self, w: np.ndarray, point: np.ndarray) -> ForceDistribution:
        """`distribute` for arrays already known to be finite, Shape (6,) and (3,) (a control tick)."""
        d = point - self.point
        if self._active is not None:
            a = self._active
            held, f, residual = _split(w, d, a.Y, a.forces_map, a.residual_map, a.inactive_map, a.descent_map)
            if held:
                return ForceDistribution(f.reshape(-1, 3), "ok", residual, self.contact_set)
        w0 = w.copy()  # the same wrench about self.point: M + (point - self.point) x F
        w0[3:] += cross3(d, w[:3])
        out = self._solve(w0, d, RESIDUAL_TOL * (1.0 + np.linalg.norm(w)))
        self._active = self._active_set(out.forces) if out.status == "ok" and self._full_rank else None
        return out

    def _active_set(self, forces: np.ndarray) -> _ActiveSet | None:
        """An answer's active set, with its solution map (see `_ActiveSet`); None when it has none.

        A contact carrying (to rounding) nothing is unloaded: all its faces are active, and
        they are dependent, so it leaves the linear system and is checked by its dual instead.
        """
        norms = np.linalg.norm(forces, axis=1)
        unloaded = norms <= PYRAMID_FACE_TOL * (1.0 + norms.max())
        f = forces.ravel()
        loaded_faces = ~unloaded[self._face_owner]
        active = (self._faces @ f <= PYRAMID_FACE_TOL * (1.0 + np.linalg.norm(f))) & loaded_faces
        cols = ~np.repeat(unloaded, 3)
        B = np.vstack([self._A[:, cols], self._faces[active][:, cols]])
        try:
            Y = np.linalg.solve(B @ B.T, np.eye(B.shape[0])[:, _ActiveSet.WRENCH_ROWS])
        except np.linalg.LinAlgError:
            return None
        descent = (self._E.T @ self._A.T)[unloaded[self._edge_owner]] if unloaded.any() else None
        return _ActiveSet.of(cols, B, Y, self._faces[~active & loaded_faces], descent)

    def _solve(self, w0: np.ndarray, d: np.ndarray, tol: float) -> ForceDistribution:
        """The QP by quadprog on the edge weights α >= 0 (f = E α), or NNLS outside the cone.

        `w0` is the wrench about `point`, `d` the caller's point less `point` (for the residual).
        On the edge weights the inequalities are plain bounds, on which quadprog's dual active
        set never cycles (on the face form it can, with duplicate contacts). The objective gains
        `EDGE_DAMPING` |α|² to be strictly convex, which moves the forces by that much.
        """
        G = self._G
        if self._range is None:
            b_eq, in_range = w0, True
        else:
            b_eq = self._range.T @ w0
            in_range = np.linalg.norm(w0 - self._range @ b_eq) <= tol
        if in_range:
            # not solved: quadprog found the constraints inconsistent (w is outside the cone), or gave NaN (degenerate)
            answer = self._qp.solve(b_eq)
            if answer.solved:
                alpha = np.maximum(answer.x, 0.0)
                residual = _residual(G @ alpha - w0, d)
                if residual <= tol:
                    return ForceDistribution((self._E @ alpha).reshape(-1, 3), "ok", residual, self.contact_set)
        alpha = nnls(self._G_scaled, w0)[0] / self._edge_scale
        residual = _residual(G @ alpha - w0, d)
        return ForceDistribution((self._E @ alpha).reshape(-1, 3), "ok" if residual <= tol else "nearest", residual,
                                 self.contact_set)


@dataclass(frozen=True, eq=False)
class _ActiveSet:
    """One active set of the distribution QP and the linear maps it makes of the wrench.

    With the loaded contacts' columns A_L of the equalities and their active faces F_a,
    B = [A_L; F_a], the KKT conditions on that set are f_L = Bᵀ y, B f_L = [w; 0], y = [λ; μ_a]:
    y = (B Bᵀ)⁻¹ [w; 0] = Y w (Y built once) and f_L = Bᵀ y. The answer is the optimum exactly when
    it solves that system (B may be near rank loss: then Y is not to be trusted), μ_a >= 0, every
    inactive face holds, and each unloaded contact i has no descent: A_iᵀ λ · e <= 0 for each edge
    e of its pyramid. Every one of these is linear in w, so each is one product with a map made
    here once (`of`).

    Attributes:
        Y: Shape (6 + a, 6): wrench -> multipliers y = [λ; μ_a].
        forces_map: Shape (3n, 6): wrench -> the stacked forces (the unloaded contacts' rows zero).
        residual_map: Shape (6 + a, 6): wrench -> B f_L - [w; 0], what rounding leaves of the system.
        inactive_map: Shape (i, 6): wrench -> the loaded contacts' inactive face values.
        descent_map: Shape (e, 6): wrench -> A_iᵀ λ · e for every edge of an unloaded contact (e = 0: none).

    `_split` checks all of these for one wrench and gives its forces.
    """

    #: B's rows (and y's) are the six wrench equalities [F; M] (λ), then one per active face (μ_a):
    #: a wrench's six rows, not the free flyer's.
    WRENCH_ROWS = slice(0, 6)
    FACE_ROWS = slice(WRENCH_ROWS.stop, None)

    Y: np.ndarray
    forces_map: np.ndarray
    residual_map: np.ndarray
    inactive_map: np.ndarray
    descent_map: np.ndarray

    @classmethod
    def of(cls, cols: np.ndarray, B: np.ndarray, Y: np.ndarray, inactive: np.ndarray, descent: np.ndarray | None) -> _ActiveSet:
        """The maps of one active set.

        Args:
            cols: Shape (3n,) bool: the loaded contacts' force components.
            B: As in the class docstring.
            Y: As in the class docstring.
            inactive: Shape (i, 3n): the loaded contacts' inactive faces.
            descent: Shape (e, 6), or None: λ -> A_iᵀ λ · e for every edge of an unloaded contact.
        """
        forces_map = np.zeros((cols.shape[0], Y.shape[1]))
        forces_map[cols] = B.T @ Y
        residual_map = B @ forces_map[cols]
        residual_map[cls.WRENCH_ROWS] -= np.eye(Y.shape[1])
        descent_map = np.zeros((0, Y.shape[1])) if descent is None else descent @ Y[cls.WRENCH_ROWS]
        maps = (Y, forces_map, residual_map, inactive @ forces_map, descent_map)
        return cls(*(np.ascontiguousarray(m) for m in maps))  # the kernel's layout


@kernel(VECTOR, VECTOR, MATRIX, MATRIX, MATRIX, MATRIX, MATRIX)
def _split(w, d, Y, forces_map, residual_map, inactive_map, descent_map):
    """The forces of one wrench on one `_ActiveSet`'s maps, and whether that set holds for it.

    Args:
        w: Shape (6,): the wrench, moments about the distributor's point + d.
        d: Shape (3,), metres.
        Y: The set's wrench -> multipliers map.
        forces_map: Its wrench -> forces map.
        residual_map: Its wrench -> system residual map.
        inactive_map: Its wrench -> inactive face values map.
        descent_map: Its wrench -> unloaded contacts' descent map.

    Returns:
        (held, f Shape (3n,), |A f - w| about the caller's point); held is False when the set's
        system, a multiplier, a face or an unloaded contact's descent says it is not this wrench's.
    """
    w0 = w.copy()  # the same wrench about the distributor's point: M + d x F
    w0[3] += d[1] * w[2] - d[2] * w[1]
    w0[4] += d[2] * w[0] - d[0] * w[2]
    w0[5] += d[0] * w[1] - d[1] * w[0]
    f = forces_map @ w0
    error = residual_map @ w0
    if not np.sqrt(np.sum(error * error)) <= RESIDUAL_TOL * (1.0 + np.sqrt(np.sum(w * w))):
        return False, f, 0.0
    y = Y @ w0
    scale = PYRAMID_FACE_TOL * (1.0 + np.abs(y).max())
    for i in range(6, y.shape[0]):  # the active faces' multipliers
        if y[i] < -scale:
            return False, f, 0.0
    face = PYRAMID_FACE_TOL * (1.0 + np.sqrt(np.sum(f * f)))
    inactive = inactive_map @ w0
    for i in range(inactive.shape[0]):
        if inactive[i] < -face:
            return False, f, 0.0
    descent = descent_map @ w0
    for i in range(descent.shape[0]):
        if descent[i] > scale:
            return False, f, 0.0
    # the residual about the caller's point: [r_F; r_M - d x r_F] (the unloaded contacts carry nothing)
    r0, r1, r2 = error[0], error[1], error[2]
    m0 = error[3] - (d[1] * r2 - d[2] * r1)
    m1 = error[4] - (d[2] * r0 - d[0] * r2)
    m2 = error[5] - (d[0] * r1 - d[1] * r0)
    return True, f, np.sqrt(r0 * r0 + r1 * r1 + r2 * r2 + m0 * m0 + m1 * m1 + m2 * m2)


def _residual(r0: np.ndarray, d: np.ndarray) -> float:
    """|r| for a wrench residual r0 about the distributor's point, measured about that point + d."""
    r = r0.copy()
    r[3:] -= cross3(d, r0[:3])
    return float(np.linalg.norm(r))


def _edges_as_forces(contact_set: ContactSet) -> np.ndarray:
    """Shape (3n, N): the stacked contact forces per unit weight of each pyramid edge."""
    U, owner = contact_set.force_generators(), contact_set.generator_owner
    E = np.zeros((3 * len(contact_set), U.shape[1]))
    for j, i in enumerate(owner):
        E[3 * i:3 * i + 3, j] = U[:, j]
    return E
