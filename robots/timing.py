"""What a scenario phase's steps cost: the timings Table I prints, measured apart from the results.

`phase_timings(result)` times, for one solved phase (`PhaseResult`), the first-case decision,
the paper's LP (eq. 5), a fresh WCM, its shift (eq. 14) and cdd on the same cone, and counts cdd's
rows. The report (`report.run_scenario`) adds them to each phase's record; nothing that plans or
controls needs them, so `PhaseResult` does not carry them.
"""

from __future__ import annotations

import numpy as np

from mcwcm.benchmark import cdd_span_to_face, time_call
from mcwcm.contact_set import ContactSet
from mcwcm.exceptions import MissingDependency
from mcwcm.force_cone import classify_force_cone
from mcwcm.lp import paper_lp

#: Each timed step runs this many times; the tables give the median.
TIMING_RUNS = 15
#: The shift Table I times, metres (a 1 cm step of the CoM along x).
SHIFT = np.array([0.01, 0.0, 0.0])


def phase_timings(result, runs: int = TIMING_RUNS) -> tuple[dict, int | None]:
    """(medians in ms, cdd's row count) for one phase.

    The medians: ``lp`` (our first-case decision), ``lp_linprog`` (the paper's LP, eq. 5, HiGHS),
    ``wcm`` (a fresh ContactSet to W), ``shifted`` (eq. 14, `SHIFT`), ``cdd`` (double description
    of the same cone; None when pycddlib is missing or fails). The row count is None then too.
    """
    cs, wcm, com = result.contact_set, result.wcm, result.stance.com
    contacts = cs.contacts
    U, normals = cs.force_generators(), cs.normals
    G = cs.wrench_generators(com)
    cdd_rows = _cdd(G)
    timing = {
        "lp": _median_ms(lambda: classify_force_cone(U, normals), runs),
        "lp_linprog": _median_ms(lambda: paper_lp(U), max(3, runs // 3)),
        "wcm": _median_ms(lambda: ContactSet(contacts).wcm(com), runs),
        "shifted": _median_ms(lambda: wcm.shift(SHIFT), 10 * runs),
        "cdd": None if cdd_rows is None else _median_ms(lambda: _cdd(G), max(3, runs // 3)),
    }
    return timing, cdd_rows


def _median_ms(step, runs: int) -> float:
    return 1e3 * float(np.median(time_call(step, runs, warmup=1)))


def _cdd(G: np.ndarray) -> int | None:
    """Cdd's row count for cone(G), or None when pycddlib is missing or fails.

    Its float mode can report a "numerical inconsistency" on these cones (docs/solvers.md, cdd).
    """
    try:
        return cdd_span_to_face(G)
    except (MissingDependency, RuntimeError):
        return None
