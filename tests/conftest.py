"""Shared helpers: random contact configurations, ground-truth checks, cdd, assert_close.

The ground truth never uses mcwcm's own cone code: feasibility is an LP on the generators
(`mcwcm.wrench_feasible_lp`, or scipy's linprog directly), facets are certified by the generators
they touch, and cdd is an independent implementation.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linprog

import mcwcm
from mcwcm.ground_truth import BOUNDARY_BAND, ON_FACET_TOL, compare_with_lp, sample_wrenches  # noqa: F401 (used by tests)
from mcwcm.linalg import rotation_from_z
from mcwcm.robots.scenarios import scenario

FAMILIES = ("vertical", "around", "parallel", "mixed", "surfaces", "duplicates")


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
    """A uniformly spread random rotation (a random z axis, then a random spin about it)."""
    R = rotation_from_z(random_unit(rng))
    a = rng.uniform(0, 2 * np.pi)
    spin = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    return R @ spin


def _mu(rng):
    return float(np.exp(rng.uniform(np.log(0.05), np.log(1.5))))


def random_contact_set(rng, n_contacts, family):
    """Random contacts of one family (1-32 contacts, 3-16 sides, mu 0.05-1.5):

    'vertical' normals near +z; 'around' any normal; 'parallel' one shared normal; 'mixed' some
    near +z, some anywhere; 'surfaces' rectangles (4 coplanar corners each, n_contacts // 4 + 1 of
    them); 'duplicates' a few contacts, each repeated exactly.
    """
    common = random_unit(rng)
    if family == "surfaces":
        contacts = []
        for i in range(max(1, n_contacts // 4)):
            n = np.array([0, 0, 1.0]) + rng.normal(scale=0.5, size=3) if rng.random() < 0.7 else random_unit(rng)
            R = rotation_from_z(n / np.linalg.norm(n))
            contacts += mcwcm.rectangle(rng.uniform(-1, 1, 3), R, rng.uniform(0.02, 0.3), rng.uniform(0.02, 0.2),
                                        _mu(rng), int(rng.integers(3, 9)), name=f"s{i}")
        return mcwcm.ContactSet(contacts)
    if family == "duplicates":
        base = random_contact_set(rng, max(1, n_contacts // 3), "mixed").contacts
        return mcwcm.ContactSet([base[i % len(base)] for i in range(max(2, n_contacts))])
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
        contacts.append(mcwcm.point_contact(rng.uniform(-1, 1, 3), n, _mu(rng), int(rng.integers(3, 17)), name=f"c{i}"))
    return mcwcm.ContactSet(contacts)


def random_contact_count(rng):
    """1-32 contacts, weighted towards the small sets where degeneracies live."""
    return int(rng.choice([1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 24, 32],
                          p=[.12, .12, .1, .1, .08, .08, .1, .07, .08, .06, .05, .04]))


def positively_spans(U):
    """Independent check that the columns of U (3, N) positively span R^3: +-e_i are all in cone(U)."""
    for i in range(3):
        for sign in (1.0, -1.0):
            e = np.zeros(3)
            e[i] = sign
            res = linprog(np.zeros(U.shape[1]), A_eq=U, b_eq=e, bounds=(0, None), method="highs")
            if res.status != 0:
                return False
    return True


def certify_facet(row, Gs, dim=6):
    """True when row . g >= 0 for all unit generators and the generators on it span dim - 1."""
    values = row @ Gs
    if values.min() < -ON_FACET_TOL:
        return False
    on = np.abs(values) < ON_FACET_TOL
    return on.sum() >= dim - 1 and np.linalg.matrix_rank(Gs[:, on], tol=1e-9) == dim - 1


def cdd_inequalities(G):
    """cdd's H-representation of cone(G) as (unit inequality rows, unit equality rows), each
    r . x >= 0 or = 0; None when cdd's floating-point mode reports a numerical inconsistency."""
    cdd = pytest.importorskip("cdd")
    mat = cdd.matrix_from_array(np.hstack([np.zeros((G.shape[1], 1)), G.T]), rep_type=cdd.RepType.GENERATOR)
    try:
        H = cdd.copy_inequalities(cdd.polyhedron_from_matrix(mat))
    except RuntimeError:
        return None
    A = np.array(H.array, dtype=float).reshape(-1, G.shape[0] + 1)[:, 1:]
    lin = np.zeros(len(A), dtype=bool)
    lin[list(H.lin_set)] = True
    A = A / np.linalg.norm(A, axis=1, keepdims=True) if len(A) else A
    return A[~lin], A[lin]


def rows_match(A, B, tol=1e-6):
    """Every row of A is within tol of some row of B."""
    if len(A) == 0:
        return True
    if len(B) == 0:
        return False
    D = np.linalg.norm(A[:, None, :] - B[None, :, :], axis=2)
    return bool(np.all(D.min(axis=1) <= tol))


def equality_projector(wcm):
    """The orthogonal projector onto the span of a WCM's equality rows (6 x 6)."""
    e = wcm.W[wcm.k - 2 * wcm.n_equalities :]
    if not len(e):
        return np.zeros((6, 6))
    U = np.linalg.svd(e.T, full_matrices=False)[0]
    B = U[:, : wcm.n_equalities]
    return B @ B.T


def same_cone(a, b, tol=1e-6):
    """Two WCMs describe the same cone: same equality subspace, same inequality rows (as sets,
    after projecting out the equality subspace, where rows are only defined up to equalities)."""
    assert a.n_equalities == b.n_equalities, (a, b)
    Pa, Pb = equality_projector(a), equality_projector(b)
    assert_close(Pa, Pb, atol=1e-8, what="equality projector")
    ia = a.W[: a.k - 2 * a.n_equalities] @ (np.eye(6) - Pa)
    ib = b.W[: b.k - 2 * b.n_equalities] @ (np.eye(6) - Pb)
    if len(ia):
        ia = ia / np.linalg.norm(ia, axis=1, keepdims=True)
    if len(ib):
        ib = ib / np.linalg.norm(ib, axis=1, keepdims=True)
    assert len(ia) == len(ib), (len(ia), len(ib))
    assert rows_match(ia, ib, tol) and rows_match(ib, ia, tol)


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)


def wall_contacts(mu, tilt=0.0, per_wall=2, rng=None, width=0.6, sides=4):
    """Contacts on two walls y = +-width whose normals point into the gap and tilt down by `tilt`
    (an overhang on both sides for tilt > 0: friction must hold the robot up)."""
    contacts = []
    for side in (1.0, -1.0):
        n = np.array([0.0, -side * np.cos(tilt), -np.sin(tilt)])
        for k in range(per_wall):
            x, z = (rng.uniform(-0.3, 0.3), rng.uniform(0, 1.5)) if rng is not None else (0.1 * k, 0.4 * k)
            contacts.append(mcwcm.point_contact([x, side * width, z], n, mu, sides))
    return mcwcm.ContactSet(contacts)


# ---- closed-loop runs, shared by the controller tests (each costs seconds: computed once) ----

@pytest.fixture(scope="session")
def chimney_problem():
    from mcwcm.controllers.pipeline.closed_loop import prepare

    return prepare(scenario("chimney"))


@pytest.fixture(scope="session")
def wall_top_problem():
    from mcwcm.controllers.pipeline.closed_loop import prepare

    return prepare(scenario("wall-top"))


#: G1's step onto a platform holding a rail (the shipped example): the G1 case of tests that run on every robot.
G1_STEP_UP = str(Path(__file__).resolve().parent.parent / "examples" / "scenarios" / "g1_step_up_rail.yaml")


@pytest.fixture(scope="session")
def g1_step_problem():
    from mcwcm.controllers.pipeline.closed_loop import prepare

    return prepare(scenario(G1_STEP_UP))


@pytest.fixture(scope="session")
def chimney_run(chimney_problem):
    from mcwcm.controllers.pipeline.closed_loop import run_closed_loop

    return run_closed_loop(*chimney_problem)


@pytest.fixture(scope="session")
def wall_top_run(wall_top_problem):
    from mcwcm.controllers.pipeline.closed_loop import run_closed_loop

    return run_closed_loop(*wall_top_problem)


# ---- how the suite spreads over two workers (pytest-xdist, `-n 2 --dist loadgroup`) ----------------

#: Files whose tests are independent samples or separate commands, with no fixture worth computing
#: once: xdist may spread their tests over the workers (the ground truth's 20 batches of 100
#: random cones take 20 s each). Every other file's tests stay together on one worker, so that
#: their module fixtures (a scenario's stances, plan and rehearsal: up to two minutes) are
#: computed once. The scenes' files (test_new_scenes, test_reach, test_check) prepare each scene in
#: its own test: kept together, test_new_scenes' four scenes alone held one worker for nine
#: minutes (G1's step-up four of them), however the rest was balanced.
SPREAD_FILES = {"test_wcm_ground_truth.py", "test_wcm_cdd.py", "test_examples.py", "test_cli.py", "test_fuzz_cli.py",
                "test_new_scenes.py", "test_reach.py", "test_check.py"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.path.name not in SPREAD_FILES:
            item.add_marker(pytest.mark.xdist_group(item.path.name))


def pytest_configure(config):
    """Compile (or load) the core's kernels before any test starts a subprocess.

    On a fresh checkout the first process to need them compiles them and says so on stderr
    (`mcwcm.compiled.COMPILING`); the command-line tests that hold a bad input to one line of
    stderr must not be that process. Under xdist this runs first in the controlling process, so
    the workers and their subprocesses find the cache.
    """
    import importlib

    for module in ("mcwcm.min_norm", "mcwcm.shift_rows"):
        importlib.import_module(module)
