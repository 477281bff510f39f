"""Shared helpers: random contact configurations, ground-truth wrenches, cdd, assert_close."""

from __future__ import annotations

import numpy as np
import pytest

import mcwcm
from mcwcm.linalg import rotation_from_z

#: Wrenches whose WCM margin is within this fraction of their norm are too close to the boundary
#: for a floating-point comparison with the LP (whose own tolerance is 1e-7); they are excluded.
BOUNDARY_BAND = 1e-6

#: Near-boundary test wrenches sit this far (relative to their norm) on either side of a facet.
NEAR_BOUNDARY_OFFSET = 1e-4


def assert_close(actual, expected, atol=1e-9, rtol=1e-9, what="value"):
    """np.allclose with a message that prints both sides."""
    a, e = np.asarray(actual, float), np.asarray(expected, float)
    assert a.shape == e.shape, f"{what}: shape {a.shape} != {e.shape}"
    if not np.allclose(a, e, atol=atol, rtol=rtol):
        diff = float(np.max(np.abs(a - e)))
        raise AssertionError(f"{what} differs by up to {diff:.3g}\nactual:\n{a}\nexpected:\n{e}")


def random_unit(rng, n=None):
    v = rng.normal(size=(3,) if n is None else (n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def random_rotation(rng):
    R = rotation_from_z(random_unit(rng))
    a = rng.uniform(0, 2 * np.pi)
    spin = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    return R @ spin


def random_contact_set(rng, n_contacts, family):
    """Random contacts of one family: 'vertical' (normals near +z), 'around' (any normal),
    'parallel' (one shared normal), 'mixed' (some near +z, some anywhere)."""
    common = random_unit(rng)
    contacts = []
    for i in range(n_contacts):
        if family == "vertical":
            n = np.array([0, 0, 1.0]) + rng.normal(scale=rng.uniform(0, 0.5), size=3)
        elif family == "around":
            n = random_unit(rng)
        elif family == "parallel":
            n = common
        else:
            n = random_unit(rng) if rng.random() < 0.3 else np.array([0, 0, 1.0]) + rng.normal(scale=0.3, size=3)
        mu = float(np.exp(rng.uniform(np.log(0.05), np.log(1.5))))
        sides = int(rng.integers(3, 17))
        contacts.append(mcwcm.point_contact(rng.uniform(-1, 1, 3), n, mu, sides, name=f"c{i}"))
    return mcwcm.ContactSet(contacts)


def test_wrenches(rng, G, wcm):
    """Wrenches inside, outside and on both sides of facets, each of unit norm."""
    N = G.shape[1]
    out = []
    for _ in range(3):
        out.append(G @ rng.exponential(size=N))  # relative interior
    for _ in range(3):
        out.append(rng.normal(size=6))  # mostly outside
    if N > 1:
        beta = rng.normal(size=N)
        out.append(G @ beta)  # in the span, often outside
    ineq = wcm.W[: wcm.k - 2 * wcm.n_equalities]
    Gs = G / np.linalg.norm(G, axis=0)
    for _ in range(3):
        if not len(ineq):
            break
        r = ineq[rng.integers(len(ineq))]
        on = np.abs(r @ Gs) < 1e-9
        if not on.any():
            continue
        xf = Gs[:, on] @ rng.uniform(0.5, 1.5, size=on.sum())
        xf /= np.linalg.norm(xf)
        out.append(xf + NEAR_BOUNDARY_OFFSET * r)
        out.append(xf - NEAR_BOUNDARY_OFFSET * r)
    return [w / np.linalg.norm(w) for w in out if np.linalg.norm(w) > 0]


def cdd_inequalities(G):
    """cdd's H-representation of cone(G): (unit inequality rows, unit equality rows), each r . x >= 0 / = 0."""
    cdd = pytest.importorskip("cdd")
    mat = cdd.matrix_from_array(np.hstack([np.zeros((G.shape[1], 1)), G.T]), rep_type=cdd.RepType.GENERATOR)
    try:
        H = cdd.copy_inequalities(cdd.polyhedron_from_matrix(mat))
    except RuntimeError:  # cdd's floating-point mode reports numerical inconsistency
        return None
    A = np.array(H.array, dtype=float).reshape(-1, G.shape[0] + 1)[:, 1:]
    lin = np.zeros(len(A), dtype=bool)
    lin[list(H.lin_set)] = True
    A = A / np.linalg.norm(A, axis=1, keepdims=True) if len(A) else A
    return A[~lin], A[lin]


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)
