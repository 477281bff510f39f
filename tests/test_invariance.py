"""Rotating and translating a whole configuration rotates and translates its WCM."""

from __future__ import annotations

import numpy as np
from conftest import FAMILIES, random_contact_count, random_contact_set, random_rotation, rows_match, same_cone

import mcwcm


def test_rigid_motion_maps_the_wcm(rng):
    for i in range(120):
        cs = random_contact_set(rng, random_contact_count(rng), FAMILIES[i % len(FAMILIES)])
        point = rng.uniform(-0.5, 0.5, 3)
        R, t = random_rotation(rng), rng.normal(size=3)
        moved = cs.transformed(R, t)
        wcm, wcm_moved = cs.wcm(point), moved.wcm(R @ point + t)
        assert wcm.k == wcm_moved.k and wcm.n_equalities == wcm_moved.n_equalities
        assert wcm.lineality == wcm_moved.lineality
        assert cs.allows_arbitrary_com_acceleration() == moved.allows_arbitrary_com_acceleration()
        # a wrench [F; M] becomes [R F; R M], so the rows become W blockdiag(R^T, R^T)
        B = np.kron(np.eye(2), R)
        same_cone(mcwcm.WCM(wcm.W @ B.T, R @ point + t, wcm.n_equalities), wcm_moved)


def test_translation_of_contacts_and_point_changes_nothing(rng):
    cs = random_contact_set(rng, 10, "surfaces")
    point, t = np.array([0.0, 0.0, 0.9]), np.array([3.0, -2.0, 0.5])
    same_cone(cs.transformed(np.eye(3), t).wcm(point + t), cs.wcm(point), tol=1e-9)


def test_rotating_about_the_normal_of_flat_ground(rng):
    cs = random_contact_set(rng, 8, "parallel")
    n = cs.contacts[0].normal
    a = 0.7
    K = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    R = np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K
    moved = cs.transformed(R, np.zeros(3))
    assert moved.force_cone().lp_skipped and np.allclose(moved.force_cone().v, n)
    assert rows_match(cs.wcm(np.zeros(3)).W @ np.kron(np.eye(2), R).T, moved.wcm(np.zeros(3)).W, 1e-6)
