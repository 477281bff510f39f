"""Contacts exactly where the duals of their friction pyramids meet: the edge of positively spanning R^3.

The family: n contacts at azimuths 2 pi k / n, each normal tilted by theta from the vertical towards
the centre (or away from it). Tilting lowers one edge of each pyramid (odd sides: the edge on -t) or
one face (8 or 12 sides: the face along +b) towards the horizontal. That edge or face makes the
angle atan(q) with the normal (q = mu for the edge, q = mu cos(pi / sides) for the face), so it is
horizontal at

    tan theta* = 1 / q        (for an edge: mu = tan of the normal's elevation, pi / 2 - theta*).

Below theta* every generator points up and the force cone is pointed (the duals of the pyramids
share an interior); at theta* the duals only touch, along the vertical, and the force cone is the
half-space f_z >= 0 (n >= 3: the horizontal generators positively span the plane) or contains the
line of the two opposite horizontal edges (n = 2); above theta* those edges dip below the plane and
the generators positively span R^3. Commit 4060218 (the best-centred direction) turned the thin side
into `SolverError: the cone has no interior direction`. On dfb5379, 13 of the 78 tests below fail:
11 raise it (offsets -1e-9 and -1e-12, and theta* itself computed through arctan, sin and cos,
where the mean generator's margin of 4e-17 passed for the force cone's v); at -1e-6 one WCM has
rows that are not facets and one rotated set gives a different cone (hulls taken with the
best-centred direction, whose margin there is 1e-6: points spread a million apart).

At theta* the construction is exact in floating point: q and the tilt's (s, c) have short mantissas
with c = s q exactly, so the horizontal generators have f_z == 0.0, whatever order the product
R @ u is summed in. Every answer is compared with the ground-truth LP; at theta* the rows are also
certified facets, matched with cdd, and, where the cone is a support polygon, with the polygon.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from conftest import (
    cdd_inequalities,
    certify_facet,
    compare_with_lp,
    positively_spans,
    random_rotation,
    rows_match,
    same_cone,
    sample_wrenches,
)

import mcwcm
from mcwcm.contacts import pyramid_generators_local

#: Offsets of the tilt from theta* (rad): the boundary itself and either side of it.
AROUND = (-1e-6, 0.0, 1e-6)

#: The thin side, where commit 4060218 raised SolverError (the force cone pointed by 1e-9 to 1e-12).
THIN = (-1e-9, -1e-12)


def _short(x: float, bits: int) -> float:
    """x rounded to `bits` significant bits."""
    m, e = np.frexp(x)
    return float(np.ldexp(np.round(np.ldexp(m, bits)), int(e) - bits))


def _significant_bits(x: float) -> int:
    n = Fraction(x).numerator
    while n % 2 == 0:
        n //= 2
    return n.bit_length()


def _exact_tilt(q: float) -> tuple[float, float]:
    """(s, c) with c = s q exactly and s^2 + c^2 = 1 to about 1e-15: tan theta* = s / c = 1 / q."""
    s = _short(1.0 / np.sqrt(1.0 + q * q), 53 - _significant_bits(q))
    c = s * q
    assert Fraction(c) == Fraction(s) * Fraction(q)  # the product is exact
    return s, c


def _face_mu(sides: int, near: float) -> tuple[float, float]:
    """A mu near `near` whose face along +b has one short b coordinate q on both of its edges."""
    U = pyramid_generators_local(1.0, sides)
    i = int(np.argmax(U[1]))
    assert sum(U[1] == U[1, i]) == 2  # the face's two edges have bitwise the same b coordinate
    C = float(U[1, i])
    for bits in range(4, 12):
        q = _short(near * C, bits)
        mu = q / C
        for _ in range(64):  # walk mu by ulps until mu * C rounds to q
            if float(pyramid_generators_local(mu, sides)[1, i]) == q:
                return mu, q
            mu = float(np.nextafter(mu, np.inf if mu * C < q else -np.inf))
    raise AssertionError(f"no mu near {near} gives a short face coordinate for {sides} sides")


def touching_duals(mu, sides, align, offset=0.0, n=3, heights=(0.0, 0.0, 0.0, 0.0), inward=True, radius=0.5,
                   exact=True):
    """The family, tilted by theta* + offset (rad): `align` "edge" (odd sides, mu with a short
    mantissa) or "face" (8 or 12 sides, mu moved by ulps to make q short). Contacts k = 0..n-1 at
    distance `radius` from the vertical axis, raised by heights[k]; their normals lean towards the
    axis when `inward`, away from it otherwise. With `exact` False, theta* itself goes through
    arctan, sin and cos like any other tilt (the horizontal generators then have f_z of 1e-16)."""
    if align == "edge":
        assert sides % 2 == 1 and _significant_bits(mu) <= 8, (sides, mu)
        q = mu
    else:
        mu, q = _face_mu(sides, mu)
    if offset == 0.0 and exact:
        s, c = _exact_tilt(q)
    else:
        theta = np.arctan2(1.0, q) + offset
        s, c = np.sin(theta), np.cos(theta)
    if align == "edge":  # tilt about b, the normal towards -t: the edge (-mu, ~0, 1) goes to f_z = c - s mu
        tilt, lean = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]]), np.array([-1.0, 0.0, 0.0])
    else:  # tilt about t, the normal towards +b: the face's edges (+-x, q, 1) go to f_z = c - s q
        tilt, lean = np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]]), np.array([0.0, 1.0, 0.0])
    contacts = []
    for k in range(n):
        a = 2.0 * np.pi * k / n
        Rz = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])
        # Rz's last row is exactly (0, 0, 1): each contact's f_z row is the tilt's, bit for bit
        position = (-radius if inward else radius) * (Rz @ lean) + np.array([0.0, 0.0, heights[k]])
        contacts.append(mcwcm.Contact(position, Rz @ tilt, mu, sides, name=f"c{k}"))
    return mcwcm.ContactSet(contacts)


#: (mu, sides, align, n, heights, inward): edges and faces, 2-4 contacts, flat and stepped, both leans.
VARIANTS = {
    "edge-3-sides": (0.5, 3, "edge", 3, (0.0, 0.0, 0.0), True),
    "edge-5-sides-outward": (0.25, 5, "edge", 3, (0.0, 0.0, 0.0), False),
    "edge-four-contacts": (1.0, 3, "edge", 4, (0.0, 0.0, 0.0, 0.0), True),
    "edge-stepped": (0.75, 7, "edge", 3, (0.0, 0.1, 0.3), True),
    "edge-line": (0.5, 3, "edge", 2, (0.0, 0.0), True),
    "face-8-sides": (0.5, 8, "face", 3, (0.0, 0.0, 0.0), True),
    "face-12-sides-outward": (0.3, 12, "face", 4, (0.0, 0.0, 0.0, 0.0), False),
    "face-stepped": (1.0, 8, "face", 3, (0.0, 0.2, 0.1), False),
}


def _family(name, offset, exact=True):
    mu, sides, align, n, heights, inward = VARIANTS[name]
    return touching_duals(mu, sides, align, offset, n=n, heights=heights, inward=inward, exact=exact)


def _check_against_lp(cs, rng, draws=3, points=((0.1, -0.2, 0.9),)):
    """The WCM at the centroid and at `points` agrees with the LP on sampled wrenches; returns the centroid's."""
    wcm = cs.wcm(cs.centroid)
    kinds = set()
    for p in (cs.centroid, *map(np.asarray, points)):
        w = wcm.at(p)
        G = cs.wrench_generators(p)
        wrenches = [x for _ in range(draws) for x in sample_wrenches(rng, G, w)]
        bad, checked = compare_with_lp(cs, w, p, wrenches)
        assert not bad, f"W and the LP disagree at {p}: {bad}"
        assert checked >= 3 * draws
        kinds |= {kind for kind, _ in wrenches}
    if wcm.k > 2 * wcm.n_equalities:
        assert {"near-in", "near-out"} <= kinds  # wrenches on both sides of facets were compared
    return wcm


def _inequalities(wcm):
    return wcm.W[: wcm.k - 2 * wcm.n_equalities]


@pytest.mark.parametrize("name", VARIANTS)
def test_the_boundary_is_exact_and_the_force_cone_changes_there(name):
    _, _, align, n, _, _ = VARIANTS[name]
    at = _family(name, 0.0)
    U = at.force_generators()
    assert U[2].min() == 0.0  # exactly, not 1e-17
    assert int(np.sum(U[2] == 0.0)) == n * (1 if align == "edge" else 2)  # one edge or one face per contact
    fc = at.force_cone()
    assert not fc.arbitrary and fc.v is None and not positively_spans(U)  # the duals only touch
    below, above = _family(name, -1e-6).force_cone(), _family(name, 1e-6).force_cone()
    assert below.v is not None and below.margin > 0 and not positively_spans(_family(name, -1e-6).force_generators())
    assert above.arbitrary and positively_spans(_family(name, 1e-6).force_generators())


@pytest.mark.parametrize("offset", AROUND + THIN)
@pytest.mark.parametrize("name", VARIANTS)
def test_the_wcm_agrees_with_the_lp_at_and_around_the_boundary(name, offset, rng):
    cs = _family(name, offset)
    wcm = _check_against_lp(cs, rng)
    G = cs.wrench_generators(cs.centroid)
    Gs = G / np.linalg.norm(G, axis=0)
    if offset in AROUND:  # far enough from rounding for a facet's generators to tell themselves apart
        assert all(certify_facet(row, Gs, wcm.dimension) for row in _inequalities(wcm))


@pytest.mark.parametrize("name", VARIANTS)
def test_the_boundary_computed_naively_gives_the_same_cone(name, rng):
    # the form the regression was met in: on dfb5379 the mean generator made a margin of 4e-17 with
    # every generator of "edge-four-contacts" and "edge-line", passed for the force cone's v, and
    # the WCM raised "the cone has no interior direction"
    naive = _family(name, 0.0, exact=False)
    assert float(np.abs(naive.force_generators()[2]).min()) < 1e-15  # horizontal to rounding (0.0 by luck or not)
    fc = naive.force_cone()
    assert not fc.arbitrary and fc.v is None  # a rounding-size margin is no dual vector
    exact = _family(name, 0.0)
    same_cone(exact.wcm(exact.centroid), _check_against_lp(naive, rng))


#: At theta*: (inequality rows, lineality, equality pairs). Flat faces: any horizontal force and yaw
#: moment, and the vertical load's centre of pressure inside the contacts' polygon (n rows, lineality
#: 3). Flat edges: horizontal forces are free (lineality 2) and the yaw moment is bounded too. Each
#: count is cdd's, every row certified a facet.
AT_THE_BOUNDARY = {
    "edge-3-sides": (5, 2, 0),
    "edge-5-sides-outward": (5, 2, 0),
    "edge-four-contacts": (6, 2, 0),
    "edge-stepped": (47, 0, 0),
    "edge-line": (4, 1, 1),
    "face-8-sides": (3, 3, 0),
    "face-12-sides-outward": (4, 3, 0),
    "face-stepped": (36, 0, 0),
}


@pytest.mark.parametrize("name", VARIANTS)
def test_the_rows_at_the_boundary_are_the_facets(name):
    cs = _family(name, 0.0)
    wcm = cs.wcm(cs.centroid)
    rows, lineality, n_eq = AT_THE_BOUNDARY[name]
    assert (wcm.k - 2 * wcm.n_equalities, wcm.lineality, wcm.n_equalities) == (rows, lineality, n_eq)
    G = cs.wrench_generators(cs.centroid)
    Gs = G / np.linalg.norm(G, axis=0)
    ours = _inequalities(wcm)
    assert all(certify_facet(row, Gs, wcm.dimension) for row in ours)
    assert np.linalg.matrix_rank(ours, tol=1e-9) == wcm.dimension - lineality  # what the rows leave free
    A, E = cdd_inequalities(G)
    assert len(E) == n_eq
    if n_eq:  # rows are defined up to the equalities: project cdd's as ours are
        A = A - (A @ E.T) @ E
        A /= np.linalg.norm(A, axis=1, keepdims=True)
    assert len(A) == rows and rows_match(A, ours) and rows_match(ours, A)


@pytest.mark.parametrize("name", ["face-8-sides", "face-12-sides-outward"])
def test_flat_faces_at_the_boundary_leave_the_support_polygon(name):
    cs = _family(name, 0.0)
    c = cs.centroid
    v = np.array([contact.position[:2] - c[:2] for contact in cs.contacts])  # counter-clockwise
    polygon = []
    for v1, v2 in zip(v, np.roll(v, -1, axis=0), strict=True):
        e = v2 - v1
        # f_z (e x (cop - v1)) >= 0 with cop = (-m_y, m_x) / f_z, moments about the centroid
        polygon.append([0.0, 0.0, -(e[0] * v1[1] - e[1] * v1[0]), e[0], e[1], 0.0])
    polygon = np.array(polygon) / np.linalg.norm(polygon, axis=1, keepdims=True)
    W = cs.wcm(c).W
    assert len(W) == len(v) and rows_match(W, polygon, 1e-12) and rows_match(polygon, W, 1e-12)


@pytest.mark.parametrize("offset", AROUND)
@pytest.mark.parametrize("name", ["edge-3-sides", "edge-stepped", "edge-line", "face-8-sides"])
def test_a_rotated_family_gives_the_rotated_cone(name, offset, rng):
    cs = _family(name, offset)
    wcm = cs.wcm(cs.centroid)
    for _ in range(2):  # the rotation breaks the exact zeros: the boundary is then within rounding
        R, t = random_rotation(rng), rng.normal(size=3)
        moved = cs.transformed(R, t)
        moved_wcm = _check_against_lp(moved, rng, draws=2, points=())
        assert (moved_wcm.k, moved_wcm.lineality) == (wcm.k, wcm.lineality)
        B = np.kron(np.eye(2), R)  # [F; M] -> [R F; R M]
        same_cone(mcwcm.WCM(wcm.W @ B.T, moved.centroid, wcm.n_equalities), moved_wcm)
