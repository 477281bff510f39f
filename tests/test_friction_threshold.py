import numpy as np
import pytest
from conftest import positively_spans, random_contact_set, wall_contacts

import mcwcm
from mcwcm.friction_threshold import MU_FLOOR, friction_threshold, with_mu


def _check_bracket(cs, result):
    """The bracket against the LP: arbitrary at `upper`, not at `lower`, and tight."""
    assert positively_spans(with_mu(cs, result.upper).force_generators())
    if result.lower > 0.0:
        assert not positively_spans(with_mu(cs, result.lower).force_generators())
        assert result.upper - result.lower <= 1e-6 * result.upper


@pytest.mark.parametrize("sides", [4, 6])
@pytest.mark.parametrize("tilt", [0.05, 0.2, 0.45])
def test_overhanging_walls_need_the_friction_that_holds_the_robot_up(tilt, sides):
    """Walls tilted down by `tilt`: friction must lift. The wall's upward tangent is the contact
    frame's bitangent, so the edge that lifts most rises mu * max|sin a_i| (eq. 3's angles a_i)
    per unit normal force: the threshold is tan(tilt) / max|sin a_i| (sqrt(2) tan(tilt) for m = 4)."""
    cs = wall_contacts(0.8, tilt, sides=sides)
    result = friction_threshold(cs, mu_max=5.0)
    angles = 2.0 * np.pi * (np.arange(1, sides + 1) - 0.5) / sides
    expected = np.tan(tilt) / np.abs(np.sin(angles)).max()
    assert result.upper == pytest.approx(expected, rel=2e-6)
    _check_bracket(cs, result)


def test_bracket_holds_on_random_configurations(rng):
    checked = 0
    for _ in range(30):
        cs = random_contact_set(rng, int(rng.integers(2, 7)), "around")
        result = friction_threshold(cs, mu_max=3.0)
        if result is None:
            assert not positively_spans(with_mu(cs, 3.0).force_generators())
            continue
        _check_bracket(cs, result)
        checked += 1
    assert checked >= 5  # the sample must reach the interesting case


def test_parallel_opposite_walls_need_no_friction_at_all():
    result = friction_threshold(wall_contacts(0.8))
    assert result.vanishes and result.upper == MU_FLOOR
    _check_bracket(wall_contacts(0.8), result)


def test_ground_alone_never_allows_arbitrary_acceleration():
    cs = mcwcm.ContactSet(mcwcm.rectangle([0, 0, 0], np.eye(3), 0.2, 0.1, 0.8))
    assert friction_threshold(cs, mu_max=100.0) is None


def test_bad_mu_max_is_a_clear_error():
    with pytest.raises(mcwcm.InvalidContact, match="mu_max"):
        friction_threshold(wall_contacts(0.8), mu_max=-1.0)
