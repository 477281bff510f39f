"""Contacts: the paper's eq. 3 generators, frames, surfaces, and every bad input."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import assert_close

import mcwcm
from mcwcm.linalg import rotation_from_z


@pytest.mark.parametrize("mu,m", [(0.8, 4), (0.3, 3), (1.2, 7), (0.05, 16)])
def test_generators_follow_eq_3(mu, m):
    U = mcwcm.pyramid_generators_local(mu, m)
    for i in range(1, m + 1):
        a = 2 * np.pi * (i - 0.5) / m
        assert_close(U[:, i - 1], [mu * np.cos(a), mu * np.sin(a), 1.0], atol=1e-15)
    # the edges lie on the Coulomb cone
    assert_close(np.hypot(U[0], U[1]), np.full(m, mu), atol=1e-15)


def test_world_generators_are_rotated_local_ones(rng):
    from conftest import random_rotation

    R = random_rotation(rng)
    c = mcwcm.Contact([1, 2, 3], R, 0.6, 5, "c")
    assert_close(c.force_generators(), R @ mcwcm.pyramid_generators_local(0.6, 5), atol=1e-15)
    assert_close(c.normal, R[:, 2])
    assert not c.force_generators().flags.writeable and not c.position.flags.writeable


@pytest.mark.parametrize("normal", [[0, 0, 1], [0, 0, -1], [1, 0, 0], [0.3, -0.4, 0.2], [1e-3, 0, -1]])
def test_point_contact_frame(normal):
    c = mcwcm.point_contact([0, 0, 0], normal, 0.5)
    R = c.rotation
    assert_close(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    assert_close(c.normal, np.asarray(normal) / np.linalg.norm(normal), atol=1e-12)
    if normal == [0, 0, 1]:
        assert_close(R, np.eye(3))  # flat ground: tangent x, bitangent y


def test_rectangle_corners_and_names():
    R = rotation_from_z(np.array([0.0, -1.0, 0.0]))
    corners = mcwcm.rectangle([1.0, 2.0, 3.0], R, 0.2, 0.1, 0.7, sides=6, name="hand")
    assert [c.name for c in corners] == ["hand[0]", "hand[1]", "hand[2]", "hand[3]"]
    expected = [np.array([1.0, 2.0, 3.0]) + sx * 0.1 * R[:, 0] + sy * 0.05 * R[:, 1] for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    for c, p in zip(corners, expected, strict=True):
        assert_close(c.position, p)
        assert_close(c.rotation, R)
        assert c.mu == 0.7 and c.sides == 6


def test_polygon_accepts_either_orientation_and_rejects_non_convex():
    tri = [[0.1, 0.0], [0.0, 0.1], [-0.1, -0.05]]
    assert len(mcwcm.polygon([0, 0, 0], np.eye(3), tri, 0.5)) == 3
    assert len(mcwcm.polygon([0, 0, 0], np.eye(3), tri[::-1], 0.5)) == 3
    with pytest.raises(mcwcm.InvalidContact, match="convex"):
        mcwcm.polygon([0, 0, 0], np.eye(3), [[0, 0], [1, 0], [0.2, 0.2], [0, 1]], 0.5)  # reflex vertex
    with pytest.raises(mcwcm.InvalidContact, match="convex"):
        mcwcm.polygon([0, 0, 0], np.eye(3), [[0, 0], [1, 1], [1, 0], [0, 1]], 0.5)  # crossing
    with pytest.raises(mcwcm.InvalidContact, match="area"):
        mcwcm.polygon([0, 0, 0], np.eye(3), [[0, 0], [1, 0], [2, 0]], 0.5)
    with pytest.raises(mcwcm.InvalidContact, match="vertices"):
        mcwcm.polygon([0, 0, 0], np.eye(3), [[0, 0], [1, 0]], 0.5)
    with pytest.raises(mcwcm.InvalidContact, match="vertices"):
        mcwcm.polygon([0, 0, 0], np.eye(3), [[0, 0, 0], [1, 0, 0], [0, 1, 0]], 0.5)


NOT_A_ROTATION = [[1, 0, 0], [0, 1, 0], [0, 0, 1.01]]
REFLECTION = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"position": [np.nan, 0, 0]}, "contact.position must be finite"),
        ({"position": [0, 0]}, "contact.position must have shape (3,)"),
        ({"position": "here"}, "contact.position must be numbers"),
        ({"position": [0, np.inf, 0]}, "contact.position must be finite"),
        ({"mu": 0.0}, "contact.mu must be > 0, got 0.0"),
        ({"mu": -0.5}, "contact.mu must be > 0, got -0.5"),
        ({"mu": float("nan")}, "contact.mu must be finite"),
        ({"mu": True}, "contact.mu must be a number"),
        ({"mu": "0.5"}, "contact.mu must be a number"),
        ({"sides": 2}, "contact.sides must be >= 3, got 2"),
        ({"sides": 4.0}, "contact.sides must be a whole number"),
        ({"sides": True}, "contact.sides must be a whole number"),
        ({"rotation": NOT_A_ROTATION}, "contact.rotation must be orthonormal"),
        ({"rotation": REFLECTION}, "contact.rotation must have determinant +1"),
        ({"rotation": np.eye(2)}, "contact.rotation must have shape (3, 3)"),
        ({"rotation": [[np.nan] * 3] * 3}, "contact.rotation must be finite"),
        ({"name": 3}, "contact.name must be a string"),
    ],
)
def test_bad_contact_raises_with_the_field_and_value(kwargs, message):
    args = {"position": [0, 0, 0], "rotation": np.eye(3), "mu": 0.5, "sides": 4, "name": "c", **kwargs}
    with pytest.raises(mcwcm.InvalidContact) as err:
        mcwcm.Contact(**args)
    assert message in str(err.value)


@pytest.mark.parametrize(
    "normal,message",
    [([0, 0, 0], "must be a non-zero vector"), ([0, 0, 1e-12], "must be a non-zero vector"),
     ([np.nan, 0, 1], "must be finite"), ([0, 1], "shape (3,)")],
)
def test_bad_normal(normal, message):
    with pytest.raises(mcwcm.InvalidContact, match=r"contact\.normal") as err:
        mcwcm.point_contact([0, 0, 0], normal, 0.5)
    assert message in str(err.value)


@pytest.mark.parametrize(
    "length,width,message",
    [(0.0, 0.1, "length must be > 0"), (-0.2, 0.1, "length must be > 0"), (0.2, float("nan"), "width must be finite")],
)
def test_bad_rectangle(length, width, message):
    with pytest.raises(mcwcm.InvalidContact) as err:
        mcwcm.rectangle([0, 0, 0], np.eye(3), length, width, 0.5)
    assert message in str(err.value)


def test_contact_set_rejects_empty_and_foreign_entries():
    with pytest.raises(mcwcm.InvalidContact, match="at least one contact"):
        mcwcm.ContactSet([])
    with pytest.raises(mcwcm.InvalidContact, match=r"contacts\[1\] must be a Contact"):
        mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.5), "floor"])
    with pytest.raises(mcwcm.InvalidContact, match="iterable"):
        mcwcm.ContactSet(3)


def test_contact_set_generators(rng):
    contacts = [mcwcm.point_contact(rng.normal(size=3), rng.normal(size=3), 0.4 + i / 10, 3 + i) for i in range(4)]
    cs = mcwcm.ContactSet(contacts)
    U = cs.force_generators()
    assert U.shape == (3, 3 + 4 + 5 + 6) and cs.n_generators == 18 and len(cs) == 4
    assert_close(U, np.hstack([c.force_generators() for c in contacts]))
    point = np.array([0.1, -0.2, 0.9])
    G = cs.wrench_generators(point)
    positions = np.hstack([np.repeat(c.position[:, None], c.sides, axis=1) for c in contacts])
    assert_close(G[:3], U)
    assert_close(G[3:], np.cross((positions.T - point), U.T).T, atol=1e-14)  # Gamma = [r]x R U
    assert list(cs.generator_owner) == [0] * 3 + [1] * 4 + [2] * 5 + [3] * 6
    with pytest.raises(mcwcm.InvalidWrench, match="point"):
        cs.wrench_generators([0, np.nan, 0])
    with pytest.raises(mcwcm.InvalidWrench, match="point"):
        cs.wcm([0, 0])


def test_transformed_rejects_a_bad_rotation(rng):
    cs = mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.5)])
    with pytest.raises(mcwcm.InvalidContact, match="rotation"):
        cs.transformed(np.diag([1.0, 1.0, -1.0]), np.zeros(3))
    with pytest.raises(mcwcm.InvalidContact, match="translation"):
        cs.transformed(np.eye(3), [0, 0, np.nan])


@pytest.mark.parametrize("bad", ["abc", [0, "x", 0], [[0, 0, 0]], None])
def test_bad_point_for_wrench_generators_names_the_field(bad):
    cs = mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.5)])
    with pytest.raises(mcwcm.InvalidWrench, match="point"):
        cs.wrench_generators(bad)


def test_a_contact_knows_its_surface_as_data():
    corners = mcwcm.rectangle([0, 0, 0], np.eye(3), 0.2, 0.1, 0.8, name="left_sole[x]")  # brackets in a name parse nothing
    assert {c.surface for c in corners} == {"left_sole[x]"} and corners[2].name == "left_sole[x][2]"
    plate = mcwcm.polygon([0, 0, 0], np.eye(3), [[0.1, 0], [0, 0.1], [-0.1, 0]], 0.5, name="plate")
    assert [c.surface for c in plate] == ["plate"] * 3
    assert mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.5, name="hand").surface == ""
    moved = mcwcm.ContactSet(corners).transformed(np.eye(3), [1.0, 0, 0])
    assert {c.surface for c in moved} == {"left_sole[x]"}
    with pytest.raises(mcwcm.InvalidContact, match=r"contact\.surface must be a string"):
        mcwcm.Contact([0, 0, 0], np.eye(3), 0.5, surface=3)
