"""Far from the contacts and after large shifts: the right answer, or a clear error, never a wrong one.

The truth is the LP at the contacts' centroid, where it is well conditioned. Each sampled wrench
is moved from there to points 1 m to 1e6 m away (M_p = M_c + (c - p) x F, which changes nothing
physically), and there it is put to the WCM computed at p, to the WCM at c shifted to p (eq. 14),
and to the LP at p. All three must agree with the truth; past the stated range the answer is an
error.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import FAMILIES, random_contact_set, sample_wrenches

import mcwcm
from mcwcm.limits import MAX_COORDINATE

DISTANCES = (1.0, 1e2, 1e4, 0.999e6)

#: Wrenches (unit norm at the centroid) whose WCM margin there is within this of zero are too close
#: to the boundary for the LP's tolerance (1e-7) to decide; they are left out.
BAND = 1e-6


def _moved(w_c: np.ndarray, c: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The same wrench with moments about p instead of c."""
    return np.concatenate([w_c[:3], w_c[3:] + np.cross(c - p, w_c[:3])])


def _far_point(rng, c: np.ndarray, distance: float) -> np.ndarray:
    u = rng.normal(size=3)
    p = c + distance * u / np.linalg.norm(u)
    return np.clip(p, -MAX_COORDINATE, MAX_COORDINATE)


def _cases(seed: int, n_sets: int):
    rng = np.random.default_rng(seed)
    for i in range(n_sets):
        cs = random_contact_set(rng, int(rng.integers(1, 13)), FAMILIES[i % len(FAMILIES)])
        c = cs.centroid
        home = cs.wcm(c)
        wrenches = [w for _, w in sample_wrenches(rng, cs.wrench_generators(c), home)]
        yield rng, cs, home, [(w, mcwcm.wrench_feasible_lp(cs, w, c)) for w in wrenches if abs(home.margin(w)) > BAND]


@pytest.mark.parametrize("seed", [0, 1])
def test_far_points_agree_with_the_lp_at_the_centroid(seed):
    checked = 0
    for rng, cs, home, samples in _cases(seed, 18):
        c = cs.centroid
        for distance in DISTANCES:
            p = _far_point(rng, c, distance)
            at_p, shifted = cs.wcm(p), home.shift(p - c)
            assert at_p.dimension == home.dimension, f"{distance:g} m: the cone became {at_p.dimension}-D"
            for w_c, truth in samples:
                w_p = _moved(w_c, c, p)
                got = (at_p.contains(w_p, tol=0.0), shifted.contains(w_p, tol=0.0), mcwcm.wrench_feasible_lp(cs, w_p, p))
                assert got == (truth,) * 3, f"{distance:g} m from {cs}: (WCM at p, shifted WCM, LP at p) = {got}, truth {truth}"
                checked += 1
    assert checked > 300


def test_the_issue_examples():
    soles = [mcwcm.rectangle([0, y, 0], np.eye(3), 0.21, 0.13, 0.8) for y in (0.1, -0.1)]
    cs = mcwcm.ContactSet(soles[0] + soles[1])
    wcm = cs.wcm([0, 0, 0.9])
    with pytest.raises(mcwcm.InvalidWrench, match=r"delta moves the WCM's point to .* outside ±1e\+06 m"):
        wcm.shift([1e9, 0, 0])
    pull = [0, 0, -900, 0, 0, 0]
    far = wcm.shift([0.99e6, 0, 0])
    assert np.isfinite(far.W).all() and not far.contains(pull) and far.margin(pull) < 0
    assert not mcwcm.wrench_feasible_lp(cs, pull, [0.99e6, 0, 0.9])
    p = np.array([0.999e6, 0, 0])
    stand = np.concatenate([[0, 0, 900.0], np.cross(cs.centroid - p, [0, 0, 900.0])])
    assert cs.wcm(p).dimension == 6 and cs.wcm(p).contains(stand) and mcwcm.wrench_feasible_lp(cs, stand, p)
    # 1e4 m away: the old oracle's tolerance grew with the moment and called this pull feasible
    p = np.array([1e4, 0, 0.9])
    tilted = np.concatenate([[0, 0, 900.0], np.cross(cs.centroid - p, [0, 0, 900.0]) + np.array([0, 400.0, 0])])
    assert not mcwcm.wrench_feasible_lp(cs, tilted, p) and not cs.wcm(p).contains(tilted, tol=0.0)


def test_points_outside_the_range_are_refused_by_name():
    cs = mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.5)])
    for call, field in [(lambda: cs.wcm([2e6, 0, 0]), "point"), (lambda: cs.wrench_generators([0, 0, 1e300]), "point"),
                        (lambda: cs.wcm([0, 0, 0]).at([0, -3e6, 0]), "point"),
                        (lambda: mcwcm.wrench_feasible_lp(cs, np.zeros(6), [1e7, 0, 0]), "point"),
                        (lambda: mcwcm.point_contact([1e7, 0, 0], [0, 0, 1], 0.5), "contact.position")]:
        with pytest.raises(mcwcm.McwcmError, match=rf"^{field} must lie within ±1e\+06 m"):
            call()


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")  # numpy's, before the error that explains it
def test_margin_is_never_nan_and_zero_rows_are_refused():
    with pytest.raises(mcwcm.InvalidWrench, match=r"W\[1\] is a zero row"):
        mcwcm.WCM([[1, 0, 0, 0, 0, 0], [0] * 6], [0, 0, 0])
    wcm = mcwcm.WCM([[0, 0, 3.0, 0, 0, 0]], [0, 0, 0])  # rows are normalised: the same cone
    assert wcm.W.tolist() == [[0, 0, 1.0, 0, 0, 0]] and wcm.margin([0, 0, 2.0, 0, 0, 0]) == 2.0
    with pytest.raises(mcwcm.InvalidWrench, match="row values overflow"):
        mcwcm.WCM([[1, 1, 1, 1, 1, 1]], [0, 0, 0]).margin(np.full(6, 1.7e308))
    with pytest.raises(mcwcm.InvalidWrench, match="wrench must be finite"):
        wcm.margin([0, 0, np.nan, 0, 0, 0])


def test_the_lp_oracle_does_not_depend_on_the_size_or_place_of_the_wrench():
    rng = np.random.default_rng(5)
    cs = random_contact_set(rng, 6, "vertical")
    c = cs.centroid
    for _, w in sample_wrenches(rng, cs.wrench_generators(c), cs.wcm(c)):
        if abs(cs.wcm(c).margin(w)) < BAND:
            continue
        truth = mcwcm.wrench_feasible_lp(cs, w, c)
        for scale in (1e-9, 1.0, 1e9):
            assert mcwcm.wrench_feasible_lp(cs, scale * w, c) == truth
            assert mcwcm.wrench_relative_residual_lp(cs, scale * w, c) == pytest.approx(
                mcwcm.wrench_relative_residual_lp(cs, w, c), abs=1e-7)
