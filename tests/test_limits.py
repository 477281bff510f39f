"""The stated input range (mcwcm.limits): every answer inside it agrees with the LP; past it, a named error."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import compare_with_lp, sample_wrenches

import mcwcm
from mcwcm import limits
from mcwcm.config import configuration_from_document

UP = [0.0, 0.0, 1.0]


def _near_vertical(rng):
    return np.array(UP) + rng.normal(scale=0.4, size=3)


def _points(rng, n: int, mu: float = 0.6, sides: int = 4, centre: float = 0.0, spread: float = 1.0) -> list:
    return [mcwcm.point_contact(centre + rng.uniform(-spread, spread, 3), _near_vertical(rng), mu, sides) for _ in range(n)]


EDGES = {
    "mu at its least": lambda rng: _points(rng, 6, mu=limits.MIN_MU),
    "mu at its largest": lambda rng: _points(rng, 3, mu=limits.MAX_MU),
    "sides at the limit": lambda rng: _points(rng, 4, sides=limits.MAX_SIDES),
    "a cluster at the edge": lambda rng: _points(rng, 6, centre=0.999e6),
    "spread over the range": lambda rng: _points(rng, 6, spread=1e6),
    "within a micrometre": lambda rng: _points(rng, 6, spread=1e-6),
}


@pytest.mark.parametrize("edge", EDGES)
def test_answers_at_the_edges_of_the_range_agree_with_the_lp(edge):
    rng = np.random.default_rng(len(edge))
    checked = 0
    for _ in range(4):
        cs = mcwcm.ContactSet(EDGES[edge](rng))
        for point in (cs.centroid, cs.centroid + rng.normal(size=3)):
            wcm = cs.wcm(point)
            bad, n = compare_with_lp(cs, wcm, point, sample_wrenches(rng, cs.wrench_generators(point), wcm))
            assert not bad, f"{edge}: W and the LP disagree on {bad}"
            checked += n
    assert checked >= 40


def test_the_largest_set_allowed_agrees_with_the_lp():
    rng = np.random.default_rng(0)
    cs = mcwcm.ContactSet(_points(rng, 64, sides=8))
    assert cs.n_generators == limits.MAX_GENERATORS
    wcm = cs.wcm(cs.centroid)
    bad, n = compare_with_lp(cs, wcm, cs.centroid, sample_wrenches(rng, cs.wrench_generators(cs.centroid), wcm))
    assert not bad and n >= 6


def _point(**kw):
    args = {"position": [0, 0, 0], "normal": UP, "mu": 0.5, "sides": 4} | kw
    return mcwcm.point_contact(args["position"], args["normal"], args["mu"], args["sides"])


@pytest.mark.parametrize(
    "make,message",
    [
        (lambda: _point(sides=limits.MAX_SIDES + 1), "contact.sides must be at most 64"),
        (lambda: _point(mu=limits.MIN_MU / 2), r"contact.mu must lie within \[1e-06, 1000\]"),
        (lambda: _point(mu=limits.MAX_MU * 2), r"contact.mu must lie within \[1e-06, 1000\]"),
        (lambda: _point(position=[0, 0, 1.5e6]), r"contact.position must lie within ±1e\+06 m"),
        (lambda: mcwcm.ContactSet([_point()] * (limits.MAX_CONTACTS + 1)), "contacts must hold at most 128 contacts"),
        (lambda: mcwcm.ContactSet([_point(sides=64)] * 9), "576 pyramid edges in all, more than the 512"),
        (lambda: mcwcm.polygon([0, 0, 0], np.eye(3), [[np.cos(a), np.sin(a)] for a in np.linspace(0, 6, 65)], 0.5),
         "must hold 3 to 64 vertices, got 65"),
        (lambda: mcwcm.rectangle([0, 0, 0], np.eye(3), 2e6, 1, 0.5), r"contact.length must be at most 1e\+06 m"),
        (lambda: mcwcm.WCM.centroidal_wrench(2e6, [0, 0, 0]), r"mass must be at most 1e\+06 kg"),
    ],
)
def test_past_the_limits_is_a_named_error(make, message):
    with pytest.raises(mcwcm.McwcmError, match=message):
        make()


def test_limits_are_checked_before_anything_is_built():
    # 10^13 sides would need 240 TB; the check must come before the pyramid
    doc = {"contacts": [{"position": [0, 0, 0], "normal": UP, "mu": 0.5, "sides": 10**13}]}
    with pytest.raises(mcwcm.ConfigError, match=r"contacts\[0\]\.sides must be at most 64"):
        configuration_from_document(doc)
    doc = {"contacts": [{"position": [0, 0, 0], "normal": UP, "mu": 0.5}] * 10**6}  # a million references to one entry
    with pytest.raises(mcwcm.ConfigError, match="contacts must hold at most 128 entries"):
        configuration_from_document(doc)


def test_the_limits_are_described_for_the_readme_and_the_help():
    rows = dict(limits.describe())
    assert rows["pyramid sides"] == "3 to 64" and rows["mu"] == "1e-06 to 1000"
    from mcwcm.cli import build_parser

    assert "force generators in one set (sum of sides)" in build_parser()._subparsers._group_actions[0].choices["analyze"].format_help()
