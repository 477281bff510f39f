"""The joint bounds made elastic, for a tick whose hard bounds cannot be met with its contacts.

Why a tick fails: under a model error or a push, a contact that arrives or is held by feedback
(`TaskSettings.contact_gains`) asks joint accelerations beyond the joints' bounds on q̈
(`JointLimits`: ±60 rad/s², and braking to a position or velocity limit). The contacts'
equalities and the box are then inconsistent by themselves, whatever the WCM says: measured on
the wall top in MuJoCo with the simulated mass × 0.9, every one of 63 failed ticks at the hands'
arrival was infeasible with the box and feasible without it, with or without the WCM's rows.

The root of it was the stances: the stance IK kept joints only 0.1 mrad inside their limits, and
the wall top's second stance had its torso and right shoulder on them, so any model error that
moved the body asked those joints past their limits to keep the hands where they were. The wall
top's stances now keep 0.03 rad (`ScenarioPhase.limit_margin`), and the tasks have integral action
(`integral_action`), which keeps the body where the stances put it.

What is left is a momentary conflict (a contact arriving fast, a push): there the box may give a
little, since 60 rad/s² is no motor's limit and the braking horizons are choices, while the
contacts and the WCM keep the robot on its supports. So a tick whose QP fails is solved again
with each bounded variable x_j split as x_j = y_j + s_j: y_j keeps the bounds, s_j costs
`ELASTIC_WEIGHT` s_j² and is at most `ELASTIC_LIMIT`. The answer meets every contact row and
every WCM row exactly and leaves the bounds by the least it must. A tick that needs no slack
never sees this problem (the hard problem is solved first), so it changes nothing where the
bounds can be met; one that needs more fails and brakes (`fallback_acceleration`).

Tried and left out: a push pins the joints it sped up at braking demands of hundreds of rad s⁻²
(`JointLimits`: braking wins), which the contacts cannot meet, and the QP fails while the push
acts. Meeting such a demand at ±`ACCELERATION_LIMIT` (in the hard box, or only in this elastic
problem's) let the chimney survive 750 N in its first phase, welded. But in the hard box a
gripper that MuJoCo's scene dragged in the wall top's last phase was no longer held, and the run
diverged; in the elastic problem alone, the chimney's undisturbed MuJoCo run slipped 7.0 mm in
its second phase, where the braking fallback leaves 3.1 mm.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ...solvers import INFINITY, DenseQP, Problem, active_set_solve

#: The most a tick may leave a bound by, rad s⁻². Uncapped, the slack that held the wall top's
#: hands at their arrival in MuJoCo with the mass × 0.9 reached 300-900 rad s⁻² on a wrist at its
#: position limit: MuJoCo's joint stop refused the motion, the hands slid and the robot fell. At
#: 30 the run with the mass × 0.95 still fell in phase 4; at 5 (a twelfth of the acceleration
#: bound) it completes, as do × 1.05 and × 1.1. Past the cap the tick fails and brakes.
ELASTIC_LIMIT = 5.0
#: The slack's weight, per (rad s⁻²)². The tasks weigh their residuals at 0.01-100 per unit
#: (`TaskSettings.weights`); a million makes a unit of bound violation cost ten thousand times
#: the CoM task's unit, so the bounds give only what the contacts force.
ELASTIC_WEIGHT = 1e6
#: The status of an answer of the elastic problem.
ELASTIC = "ELASTIC_SOLVED"


def elastic_problem(H, g, A, C, lower, upper, l_box, u_box, weight: float = ELASTIC_WEIGHT, limit: float = ELASTIC_LIMIT):
    """The QP with its finite box entries elastic (see the module docstring).

    Args:
        H: Cost, Shape (n, n).
        g: Cost, Shape (n,).
        A: Equalities, Shape (e, n).
        C: Inequality rows, Shape (r, n).
        lower: Their lower bounds, Shape (r,).
        upper: Their upper bounds, Shape (r,).
        l_box: Lower bounds on x, Shape (n,) (-INFINITY: none).
        u_box: Upper bounds on x, Shape (n,) (INFINITY: none).
        weight: Cost per unit of squared slack.
        limit: |s_j| <= limit.

    Returns:
        (H, g, A, C, lower, upper, l_box, u_box, slack columns) over [x; s]: each bounded x_j
        gets a slack column s, the rows y_j = x_j - s_j carry x_j's bounds, the box holds only
        |s| <= limit, and `slack columns` indexes the s in the new x.
    """
    n = H.shape[0]
    bounded = np.flatnonzero((l_box > -INFINITY) | (u_box < INFINITY))
    m = bounded.size
    H2 = np.zeros((n + m, n + m))
    H2[:n, :n] = H
    H2[n:, n:] = weight * np.eye(m)
    g2 = np.concatenate([g, np.zeros(m)])
    A2 = np.hstack([A, np.zeros((A.shape[0], m))])
    box_rows = np.zeros((m, n + m))
    box_rows[np.arange(m), bounded] = 1.0
    box_rows[np.arange(m), n + np.arange(m)] = -1.0
    C2 = np.vstack([np.hstack([C, np.zeros((C.shape[0], m))]), box_rows])
    lower2 = np.concatenate([lower, l_box[bounded]])
    upper2 = np.concatenate([upper, u_box[bounded]])
    u_box2 = np.concatenate([np.full(n, INFINITY), np.full(m, limit)])
    return H2, g2, A2, C2, lower2, upper2, -u_box2, u_box2, n + np.arange(m)


class ElasticQP:
    """A QP with a box solved hard first, and elastic (`elastic_problem`) only when that fails.

    The hard problem: a dense proxsuite QP (`DenseQP`) per shape, made on first use and
    warm-started after. The elastic one: quadprog's exact active set (`active_set_solve`), cold.
    Its slack weight against the regularisation spans twelve orders of magnitude, and proxsuite
    called such problems primal infeasible that an LP (HiGHS) finds feasible (every one of 92
    ticks on the wall top in MuJoCo at mass × 0.9); it is solved rarely, so exactness wins.

    Attributes:
        softened: Solves that needed the elastic problem and solved it.
    """

    def __init__(self) -> None:
        self._hard: dict = {}
        self.softened = 0

    def solve(self, key, H, g, A, b, C, lower, upper, l_box, u_box):
        """(solution, x Shape (n,), softened): the hard answer (0), else the elastic one.

        `key` names the problem's structure (its row counts are part of it). `softened` is how far
        the elastic answer leaves (l_box, u_box), in the box's units. When both fail the hard
        problem's solution is returned, with its status; the elastic answer's status is `ELASTIC`.
        """
        n = H.shape[0]
        shape = (key, A.shape[0], C.shape[0])
        qp = self._hard.get(shape)
        if qp is None:
            qp = self._hard[shape] = DenseQP(n, A.shape[0], C.shape[0], box=True)
        sol = qp.solve(H, g, A, b, C, lower, upper, l_box, u_box)
        if sol.solved:
            return sol, sol.x, 0.0
        H2, g2, A2, C2, lower2, upper2, l_box2, u_box2, _ = elastic_problem(H, g, A, C, lower, upper, l_box, u_box)
        exact = active_set_solve(Problem(H2, g2, A2, b, C2, lower2, upper2, l_box2, u_box2))
        if not exact.solved:
            return sol, sol.x, 0.0
        self.softened += 1
        x = exact.x
        elastic = dataclasses.replace(exact, status=ELASTIC, iterations=0)
        return elastic, x[:n], float(np.max(np.maximum(l_box - x[:n], x[:n] - u_box), initial=0.0))
