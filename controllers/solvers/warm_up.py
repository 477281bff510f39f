"""The solvers' first calls in a process, made once before a control loop starts.

The first call of a LAPACK routine through scipy, and of proxsuite's and quadprog's solvers, costs
far more than the next ones (dgeqrf's first call 2 ms against 10 µs; measured in all, a
controller's first tick took 5.8-6.3 ms on the wall top against 2.2-2.4 ms with this done first).
A controller calls `warm_up` when it is made, so that its first tick is a tick like the others
(a phase's first tick still builds that phase's own solver).
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.linalg import lapack

from .active_set import active_set_solve
from .problem import Problem
from .qp_solver import DenseQP


@functools.cache
def warm_up() -> dict:
    """Call every routine a control tick uses once, on small problems with known answers.

    Returns:
        Each routine's largest error against the known answer (all at rounding level), so that a
        caller (or a test) can see the calls did what they do in a tick.
    """
    errors = {}
    A, b = np.array([[1.0, 2.0, 2.0]]), np.array([3.0])
    q = np.zeros((3, 4), order="F")
    q[:, :1] = A.T
    qr, tau, _, _ = lapack.dgeqrf(q[:, :1], lwork=192, overwrite_a=1)
    y, _ = lapack.dtrtrs(np.array(qr[:1, :1], order="F"), b, trans=1)
    lapack.dorgqr(q[:, :3], tau, lwork=192, overwrite_a=1)
    errors["qr"] = float(abs(A @ (q[:, :1] @ y) - b).max())  # the particular answer meets A x = b
    box = Problem(np.eye(3), np.array([-2.0, 0.5, 0.0]), C=np.ones((1, 3)), lower=np.array([-1.0]), upper=np.array([1.0]),
                  l_box=np.zeros(3), u_box=np.ones(3))
    exact = active_set_solve(box)
    qp = DenseQP(3, 0, 1, box=True)
    for _ in range(2):  # init, then the warm-started update every later tick makes
        found = qp.solve(box.P, box.q, None, np.zeros(0), box.C, box.lower, box.upper, box.l_box, box.u_box)
    errors["proxsuite"] = float(abs(found.x - exact.x).max())
    return errors
