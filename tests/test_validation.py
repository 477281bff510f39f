"""Input checks (mcwcm.validation) and the API gaps they close: tolerances, flags, booleans and complex numbers."""

from __future__ import annotations

import time
import warnings

import numpy as np
import pytest

import mcwcm
from mcwcm.validation import one_line, real_array, show

CS = mcwcm.ContactSet(mcwcm.rectangle([0, 0, 0], np.eye(3), 0.2, 0.1, 0.8))
WCM = CS.wcm([0, 0, 0.9])
STAND = [0, 0, 900.0, 0, 0, 0]


@pytest.mark.parametrize("tol", [-1e-9, float("nan"), float("inf"), "1e-9", True, None, 1j])
def test_tolerances_are_checked(tol):
    with pytest.raises(mcwcm.InvalidWrench, match=r"^tol must be"):
        WCM.contains(STAND, tol=tol)
    with pytest.raises(mcwcm.InvalidWrench, match=r"^tol must be"):
        mcwcm.wrench_feasible_lp(CS, STAND, [0, 0, 0.9], tol=tol)


def test_integer_and_numpy_tolerances_are_accepted():
    assert WCM.contains(STAND, tol=0) and WCM.contains(STAND, tol=np.float32(1e-6))


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"n_equalities": -3}, "n_equalities must be >= 0, got -3"),
        ({"n_equalities": 2.0}, "n_equalities must be a whole number"),
        ({"n_equalities": 4}, "n_equalities = 4 needs 8 rows at the end of W, got 2 rows"),
        ({"n_equalities": 1}, r"the last 2 rows of W must be pairs \(e, -e\)"),
        ({"lineality": 7}, "lineality must be at most 6"),
        ({"force_cone": "arbitrary"}, "force_cone must be a ForceCone or None"),
    ],
)
def test_wcm_fields_are_checked(kwargs, message):
    with pytest.raises(mcwcm.InvalidWrench, match=message):
        mcwcm.WCM([[0, 0, 1, 0, 0, 0], [1, 0, 0, 0, 0, 0]], [0, 0, 0], **kwargs)


@pytest.mark.parametrize("wrench", [np.ones(6, dtype=bool), [True] * 6, np.ones(6) * (1 + 1j), [900j, 0, 0, 0, 0, 0],
                                    np.array(["1"] * 6), [None] * 6])
def test_boolean_and_complex_wrenches_are_refused(wrench):
    for call in (WCM.margin, WCM.contains, lambda w: mcwcm.wrench_feasible_lp(CS, w, [0, 0, 0.9])):
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # numpy's ComplexWarning must not be the only sign
            with pytest.raises(mcwcm.InvalidWrench, match=r"^wrench must be"):
                call(wrench)


def test_complex_points_and_accelerations_are_refused():
    with pytest.raises(mcwcm.InvalidWrench, match=r"^point must be"):
        CS.wcm([0, 0, 0.9j])
    with pytest.raises(mcwcm.InvalidWrench, match=r"^acceleration must be"):
        WCM.com_acceleration_feasible(90.0, [1j, 0, 0])


def test_the_lp_takes_contacts_or_a_contact_set_and_names_anything_else():
    assert mcwcm.wrench_feasible_lp(list(CS), STAND, [0, 0, 0.9]) and mcwcm.wrench_feasible_lp(CS.contacts, STAND, [0, 0, 0.9])
    for bad in ({"contacts": []}, WCM, "floor", [1, 2]):
        with pytest.raises(mcwcm.InvalidContact, match=r"^contact_set must be a ContactSet or a list of Contact, got"):
            mcwcm.wrench_feasible_lp(bad, STAND, [0, 0, 0.9])


def test_an_overflowing_normal_is_a_direction_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        c = mcwcm.point_contact([0, 0, 0], [1e300, 1e300, 0], 0.5)
    assert np.allclose(c.normal, [2**-0.5, 2**-0.5, 0])


@pytest.mark.parametrize(
    "make,field",
    [
        (lambda: mcwcm.Contact([0, 0, 0], np.full((3, 3), np.nan), 0.5), "contact.rotation must be finite"),
        (lambda: mcwcm.polygon([0, 0, 0], np.eye(3), [[0, 0], [np.nan, 0], [0, 1]], 0.5), "contact.vertices must be finite"),
        (lambda: mcwcm.Contact([0, 0, 0], np.diag([1.0, 1, 2]), 0.5), "contact.rotation must be orthonormal"),
        (lambda: mcwcm.Contact([0, 0, 0], np.diag([1.0, 1, -1]), 0.5), "contact.rotation must have determinant +1"),
        (lambda: mcwcm.rectangle([0, 0, 0], np.eye(3), 1e200, 1, 0.5), "contact.length must be at most"),
        (lambda: mcwcm.Contact(np.full(3, np.inf), np.eye(3), 0.5), "contact.position must be finite"),
    ],
)
def test_messages_are_one_line_and_name_the_field_written(make, field):
    with pytest.raises(mcwcm.InvalidContact) as err:
        make()
    assert str(err.value).startswith(field) and "\n" not in str(err.value), str(err.value)


def test_shown_values_are_bounded_in_time_and_length():
    shared = [0.0] * 9
    for _ in range(9):  # a billion leaves, shared by reference like YAML aliases
        shared = [shared] * 9
    t0 = time.perf_counter()
    text = show(shared) + show(10**5000) + show("x" * 10**6) + show(np.zeros((1000, 1000)))
    assert time.perf_counter() - t0 < 1.0 and len(text) < 400 and "\n" not in text
    with pytest.raises(mcwcm.InvalidWrench, match=r"^w must have shape \(3,\), got 9 entries"):
        real_array(shared, (3,), "w", mcwcm.InvalidWrench)


def test_one_line_folds_white_space_and_escapes_control_characters():
    assert one_line("a\n  b\tc") == "a b c" and one_line("a\x00b") == "a\\x00b" and one_line("x" * 100, 10) == "xxxxxxx..."
