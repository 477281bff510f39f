import numpy as np
import pytest

import mcwcm
from mcwcm.phases import check_sequence, switch_times


def _ground():
    return mcwcm.ContactSet(mcwcm.rectangle([0, 0, 0], np.eye(3), 0.2, 0.1, 0.8))


def test_phase_sequence_and_switch_times():
    phases = [mcwcm.ContactPhase(0.5, _ground(), "stand"), mcwcm.ContactPhase(1.5, _ground(), "still")]
    assert check_sequence(phases) == tuple(phases)
    np.testing.assert_allclose(switch_times(phases), [0.0, 0.5, 2.0])


@pytest.mark.parametrize("duration", [0.0, -1.0, float("nan")])
def test_bad_duration_is_a_clear_error(duration):
    with pytest.raises(mcwcm.InvalidContact, match="duration"):
        mcwcm.ContactPhase(duration, _ground(), "x")


def test_bad_contacts_and_sequences():
    with pytest.raises(mcwcm.InvalidContact, match="contact_set must be a ContactSet"):
        mcwcm.ContactPhase(1.0, [mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.8)], "x")
    with pytest.raises(mcwcm.InvalidContact, match="at least one"):
        check_sequence([])
    with pytest.raises(mcwcm.InvalidContact, match=r"phases\[1\] must be a ContactPhase"):
        check_sequence([mcwcm.ContactPhase(1.0, _ground()), "walk"])
