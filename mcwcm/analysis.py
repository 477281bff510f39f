"""One analysis of a contact configuration: classification, WCM and timings, as a plain record."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .config import Configuration
from .contact_set import ContactSet
from .wcm import WCM


@dataclass(frozen=True)
class Analysis:
    """What `mcwcm analyze` reports about one configuration.

    Attributes:
        contact_set: The contacts analysed.
        wcm: The WCM about `wcm.point`.
        mass: kg, or None; with a mass, `static_margin` is the WCM margin of standing still.
        timing_ms: Wall-clock milliseconds of each step: ``force_cone``, ``wcm`` (everything from
            the contacts to W, the force cone included), ``shift`` (one `WCM.shift`).
    """

    contact_set: ContactSet
    wcm: WCM
    mass: float | None
    timing_ms: dict[str, float] = field(default_factory=dict)

    @property
    def static_margin(self) -> float | None:
        """min(W [m (0 - g); 0]): >= 0 when the robot can stand still on these contacts (N)."""
        if self.mass is None:
            return None
        return self.wcm.margin(WCM.centroidal_wrench(self.mass, np.zeros(3)))

    def to_json(self) -> dict:
        """A JSON-ready dict: what `mcwcm analyze --json` prints."""
        fc = self.wcm.force_cone
        out = {
            "arbitrary_com_acceleration": bool(fc.arbitrary),
            "point": self.wcm.point.tolist(),
            "W": self.wcm.W.tolist(),
            "rows": self.wcm.k,
            "equality_pairs": self.wcm.n_equalities,
            "dimension": self.wcm.dimension,
            "lineality": self.wcm.lineality,
            "contacts": len(self.contact_set),
            "generators": self.contact_set.n_generators,
            "force_cone": {"method": fc.method, "lp_skipped": fc.lp_skipped, "margin": fc.margin,
                           "v": None if fc.v is None else fc.v.tolist()},
            "timing_ms": dict(self.timing_ms),
        }
        if self.mass is not None:
            out["mass"] = self.mass
            m = self.static_margin
            out["static_margin"] = m if math.isfinite(m) else None  # None: no rows, every wrench is feasible
        return out


#: Each timed step runs this many times; the report gives the median (the first call also pays
#: for warming caches, which a controller calling it every tick does not).
TIMING_REPEATS = 7

#: A timed step stops repeating once its runs have taken this long (s): a set at the generator
#: limit takes about 2 s a run, and an analysis must answer within seconds, not minutes.
TIMING_BUDGET_S = 1.0


def analyze(configuration: Configuration, point=None) -> Analysis:
    """Classify a configuration and compute its WCM about `point` (default: the file's com, else 0).

    Each step is timed on a fresh ContactSet (nothing reused from an earlier call), as the median of
    TIMING_REPEATS runs (fewer when they exceed TIMING_BUDGET_S).
    """
    p = np.zeros(3) if point is None and configuration.com is None else (configuration.com if point is None else point)
    contacts = configuration.contact_set.contacts
    fresh = ContactSet(contacts)
    wcm = fresh.wcm(p)
    timing = {
        "force_cone": median_ms(lambda: ContactSet(contacts).force_cone()),
        "wcm": median_ms(lambda: ContactSet(contacts).wcm(p)),
        "shift": median_ms(lambda: wcm.shift(np.array([0.01, 0.0, 0.0]))),
    }
    return Analysis(fresh, wcm, configuration.mass, timing)


def median_ms(step, repeats: int = TIMING_REPEATS, budget_s: float = TIMING_BUDGET_S) -> float:
    """Median wall-clock time of `step()` in milliseconds, over `repeats` runs or `budget_s` seconds."""
    times: list[float] = []
    while len(times) < repeats and sum(times) < budget_s:
        t0 = time.perf_counter()
        step()
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times))
