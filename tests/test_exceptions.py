"""Every exception class is raised by something real, and all are McwcmError."""

from __future__ import annotations

import sys

import numpy as np
import pytest

import mcwcm
from mcwcm import benchmark
from mcwcm.cone import cone_facets
from mcwcm.config import parse_configuration
from mcwcm.force_cone import classify_force_cone
from mcwcm.hull import hull_facets


def test_invalid_contact():
    with pytest.raises(mcwcm.InvalidContact) as err:
        mcwcm.point_contact([0, 0, 0], [0, 0, 1], mu=-0.5)
    assert isinstance(err.value, mcwcm.McwcmError) and isinstance(err.value, ValueError)


def test_invalid_argument_is_the_base_of_contact_and_wrench_errors():
    from mcwcm.acceleration_set import feasible_accelerations

    wcm = mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.5)]).wcm([0, 0, 1])
    with pytest.raises(mcwcm.InvalidArgument, match="bound must be > 0") as err:
        feasible_accelerations(wcm, bound=-1.0)
    assert type(err.value) is mcwcm.InvalidArgument and isinstance(err.value, ValueError)
    assert issubclass(mcwcm.InvalidContact, mcwcm.InvalidArgument) and issubclass(mcwcm.InvalidWrench, mcwcm.InvalidArgument)


def test_invalid_wrench():
    wcm = mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.5)]).wcm([0, 0, 1])
    with pytest.raises(mcwcm.InvalidWrench) as err:
        wcm.margin([np.nan] * 6)
    assert isinstance(err.value, mcwcm.McwcmError)


def test_config_error():
    with pytest.raises(mcwcm.ConfigError) as err:
        parse_configuration("contacts: 3")
    assert isinstance(err.value, mcwcm.McwcmError)


def test_solver_error_from_qhull_carries_its_status():
    flat = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])
    with pytest.raises(mcwcm.SolverError) as err:
        hull_facets(flat)
    assert err.value.solver == "qhull" and "QH" in str(err.value.status) and isinstance(err.value, mcwcm.McwcmError)


def test_solver_error_from_the_force_cone_hull():
    with pytest.raises(mcwcm.SolverError, match="force generators"):
        # planar generators around the origin (no ContactSet makes these: every pyramid spans R^3)
        classify_force_cone(np.array([[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0], [0.0, 0.0, 0.0, 0.0]]))


def test_solver_error_when_rows_cut_a_generator(monkeypatch):
    import mcwcm.cone as cone

    monkeypatch.setattr(cone, "hull_facets", lambda points: (np.array([[1.0] + [0.0] * (points.shape[1] - 1)]), np.array([0.0])))
    G = mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.5)]).wrench_generators([0, 0, 1])
    with pytest.raises(mcwcm.SolverError, match="cut a generator") as err:
        cone_facets(G, np.array([0, 0, 1.0, 0, 0, 0]))
    assert err.value.status == "generator check failed"


def test_solver_error_from_an_infeasible_lp():
    with pytest.raises(mcwcm.SolverError) as err:
        mcwcm.lp._solve(np.array([1.0]), A_ub=np.array([[1.0], [-1.0]]), b_ub=np.array([-1.0, -1.0]))
    assert err.value.solver == "highs" and err.value.status == 2


def test_missing_dependency(monkeypatch):
    monkeypatch.setitem(sys.modules, "cdd", None)
    with pytest.raises(mcwcm.MissingDependency, match="pip install") as err:
        benchmark.cdd_span_to_face(np.eye(6))
    assert isinstance(err.value, ImportError) and isinstance(err.value, mcwcm.McwcmError)


def test_base_class_catches_them_all():
    for cls in (mcwcm.InvalidContact, mcwcm.InvalidWrench, mcwcm.ConfigError, mcwcm.SolverError, mcwcm.MissingDependency):
        assert issubclass(cls, mcwcm.McwcmError)
