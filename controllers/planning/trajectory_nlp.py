"""The CoM planning NLP, built once per problem structure and re-solved with new numbers.

Variables, for K + 1 knots (`com_trajectory`): C, V, A Shape (3, K + 1), J Shape (3, K), and as
options L̇ (3, K + 1), the phase durations T (P,) and each phase's robustness level s_p; for the
force formulation α_p ≥ 0 per generator per knot of each phase, in units of the robot's weight.

    minimise   Σ_k h_k |J_k|² (+ w_L Σ_k h_k |L̇_k|²) (- w_s Σ_p s_p)
    subject to the triple integrator between knots (linear in x for fixed T)
               WCM: W_slot [F_k; (c_k - r_p) × F_k + L̇_k] / (m |g|) >= s_p   each slot of each knot
               forces: Υ_p α = F_k / (m |g|),  Γ₀,p α = (c_k × F_k + L̇_k) / (m |g|)
               bounds: start and goal (C, V) fixed, each knot's CoM box, α >= 0

with F_k = m (c̈_k - g). What changes between solves is a number, not the structure: the start
and goal, the boxes (variable bounds), the durations and reference points (parameters) and, in
the WCM formulation, the rows themselves. Each knot of each phase has a fixed number of **row
slots**; a slot holds one row of W (a parameter vector of 6) or is empty (its bound -inf). So the
lazy-row planner (`com_planner`) changes its working set without rebuilding, and IPOPT's
derivatives (CasADi SX; MX for the full-row problem) are generated once per `NLPStructure`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mcwcm.wcm import GRAVITY

from .com_trajectory import KnotGrid

#: IPOPT's bound for "no bound" (its nlp_lower_bound_inf / upper default).
NO_BOUND = np.inf


@dataclass(frozen=True)
class NLPStructure:
    """What fixes the NLP's shape (two problems with equal structures share one build).

    Attributes:
        knots_per_phase: N.
        n_phases: P.
        slots: Per phase, row slots per knot (WCM formulation; 0: the phase has no row).
        generators: Per phase, force generators (force formulation; () otherwise).
        free_angular_momentum: L̇ a variable (else 0).
        free_durations: T a variable (else a parameter).
        robust: Each phase's rows >= s_p, s_p in [0, 1] a variable, rewarded in the cost.
        fixed_rows: Every slot holds its phase's row of that index, as a constant (the full-row
            problem: W is known when building, so its entries are numbers in the derivatives,
            not parameters).
        sample_slots: Per phase, row slots at each of its `between` sample points inside every
            interval (lazy rows only; () or 0: none). The points are the LP check's: the cubic
            between knots at τ = b h / (between + 1), b = 1 .. between.
        between: Sample points per interval.
        cuts: Per phase, half-space slots n·c <= b on the CoM at each of its knots (() or 0:
            none): where IK has shown the CoM cannot go (`reachability.reach_cuts`). An empty
            slot holds 0·c <= 1.
    """

    knots_per_phase: int
    n_phases: int
    slots: tuple[int, ...] = ()
    generators: tuple[int, ...] = ()
    free_angular_momentum: bool = False
    free_durations: bool = False
    robust: bool = False
    fixed_rows: bool = False
    sample_slots: tuple[int, ...] = ()
    between: int = 0
    cuts: tuple[int, ...] = ()

    @property
    def grid(self) -> KnotGrid:
        """The knots."""
        return KnotGrid(self.knots_per_phase, self.n_phases)

    @property
    def formulation(self) -> str:
        """``"forces"`` with generators, else ``"wcm"``."""
        return "forces" if self.generators else "wcm"


class TrajectoryNLP:
    """The NLP of one `NLPStructure`, with its IPOPT solvers (a cold one, and a warm one on demand).

    Args:
        structure: The shape.
        mass: kg.
        contact_sets: Per phase, its `ContactSet` (the force formulation's generators).
        wcms: Per phase, its W (Shape (k, 6)), when `structure.fixed_rows`.
        angular_momentum_weight, robustness_weight: The cost's weights (`PlannerOptions`).
        ipopt: Extra IPOPT options (e.g. ``{"linear_solver": "mumps"}``).
    """

    def __init__(self, structure: NLPStructure, mass: float, contact_sets=None, angular_momentum_weight: float = 1e-3,
                 robustness_weight: float = 0.0, ipopt: dict | None = None, wcms=None) -> None:
        import casadi as ca

        self.ca, self.structure, self.mass = ca, structure, float(mass)
        self.weight = self.mass * float(np.linalg.norm(GRAVITY))
        self._ipopt = dict(ipopt or {})
        self._build(contact_sets, wcms, angular_momentum_weight, robustness_weight)
        self._solvers: dict = {}

    # -- layout --------------------------------------------------------------------------------

    def _build(self, contact_sets, wcms, w_L: float, w_s: float) -> None:
        ca, st = self.ca, self.structure
        P, N = st.n_phases, st.knots_per_phase
        K1 = st.grid.n_knots
        # SX (scalar graphs, cheap to evaluate) unless the rows are fixed: hundreds of constant rows
        # per knot make SX's derivative graphs large to build, where MX keeps W as one matrix
        symbol = ca.MX.sym if st.fixed_rows else ca.SX.sym
        blocks: dict[str, tuple[int, tuple[int, ...]]] = {}  # variable name -> (offset, shape)
        parts = []

        def variable(name, *shape):
            blocks[name] = (sum(int(np.prod(s)) for s in (blocks[b][1] for b in blocks)), shape)
            x = symbol(name, int(np.prod(shape)))
            parts.append(x)
            return ca.reshape(x, *shape) if len(shape) == 2 else x

        C, V, A = variable("C", 3, K1), variable("V", 3, K1), variable("A", 3, K1)
        J = variable("J", 3, K1 - 1)
        Ld = variable("Ld", 3, K1) if st.free_angular_momentum else None
        T = variable("T", P) if st.free_durations else None
        s = variable("s", P) if st.robust else None
        alphas = [variable(f"alpha{p}", g, N + 1) for p, g in enumerate(st.generators)]
        params = {}
        pparts = []

        def parameter(name, size):
            params[name] = (sum(params[q][1] for q in params), size)
            x = symbol(name, size)
            pparts.append(x)
            return x

        if T is None:
            T = parameter("T", P)
        refs = ca.reshape(parameter("refs", 3 * P), 3, P)
        lazy = not st.generators and not st.fixed_rows
        rows_par = [parameter(f"W{p}", 6 * k * (N + 1)) for p, k in enumerate(st.slots)] if lazy else []

        g, lbg, ubg = [], [], []

        def constrain(expr, lower: float, upper: float) -> int:
            """Append expr's entries (column-major) to g with these bounds; returns their offset."""
            offset = sum(len(b) for b in lbg)
            g.append(ca.vec(expr))
            lbg.append(np.full(expr.numel(), lower))
            ubg.append(np.full(expr.numel(), upper))
            return offset

        # the triple integrator, all intervals at once: h_k = T_p / N along the intervals
        h = ca.repmat(ca.horzcat(*[T[st.grid.phase_of_interval(k)] / N for k in range(K1 - 1)]), 3, 1)
        C0, V0, A0 = C[:, :-1], V[:, :-1], A[:, :-1]
        constrain(ca.vertcat(C[:, 1:] - (C0 + h * V0 + h**2 / 2 * A0 + h**3 / 6 * J),
                             V[:, 1:] - (V0 + h * A0 + h**2 / 2 * J), A[:, 1:] - (A0 + h * J)), 0.0, 0.0)
        cost = ca.sum2(h[0, :] * ca.sum1(J**2))
        if Ld is not None:
            cost += w_L * ca.sum2(h[0, :] * ca.sum1(Ld[:, :-1] ** 2))
        gravity = ca.DM(GRAVITY)
        sample_slots = st.sample_slots or (0,) * P
        sample_par = [parameter(f"S{p}", 6 * n * N * st.between) if n else None for p, n in enumerate(sample_slots)]
        lam = np.arange(1, st.between + 1) / (st.between + 1) if st.between else np.zeros(0)
        self._row_blocks = []  # per phase: [(offset in g, slots, points)] of its knot and sample row blocks
        cut_slots = st.cuts or (0,) * P
        for p in range(P):
            knots = list(st.grid.knots_of(p))
            Cp, Ap = C[:, knots], A[:, knots]
            Lp = None if Ld is None else Ld[:, knots]
            if cut_slots[p]:  # b - n·c >= 0 per slot and knot, the slots' (n, b) as columns of 4
                H = ca.reshape(parameter(f"H{p}", 4 * cut_slots[p]), 4, cut_slots[p])
                constrain(ca.repmat(H[3, :].T, 1, len(knots)) - ca.mtimes(H[:3, :].T, Cp), 0.0, NO_BOUND)
            if st.generators:  # Υ α = F / (m |g|), Γ₀ α = (c × F + L̇) / (m |g|), all knots of the phase
                F = self.mass * (Ap - ca.repmat(gravity, 1, len(knots)))
                moment = ca.cross(Cp, F, 1) + (0 if Lp is None else Lp)
                U = ca.DM(contact_sets[p].force_generators())
                G0 = ca.DM(contact_sets[p].wrench_generators(np.zeros(3))[3:])
                constrain(ca.vertcat(ca.mtimes(U, alphas[p]) - F / self.weight,
                                     ca.mtimes(G0, alphas[p]) - moment / self.weight), 0.0, 0.0)
                continue
            groups = [((Cp, Ap, Lp), st.slots[p], rows_par[p] if rows_par else None, s is not None)]
            if sample_slots[p]:  # the cubic at τ = λ h inside each of the phase's intervals
                kk = [k for k in knots[:-1] for _ in lam]
                tau = ca.repmat((T[p] / N) * ca.DM(np.tile(lam, N)).T, 3, 1)
                Cs = C[:, kk] + tau * V[:, kk] + tau**2 / 2 * A[:, kk] + tau**3 / 6 * J[:, kk]
                As = A[:, kk] + tau * J[:, kk]
                w = ca.repmat(ca.DM(np.tile(lam, N)).T, 3, 1)
                Ls = None if Ld is None else (1 - w) * Ld[:, kk] + w * Ld[:, [k + 1 for k in kk]]
                groups.append(((Cs, As, Ls), sample_slots[p], sample_par[p], False))  # between knots: >= 0
            else:
                groups.append((None, 0, None, False))
            blocks_p = []
            for points, n, par, robust in groups:
                count = 0 if points is None else points[0].shape[1]
                if n == 0 or count == 0:
                    blocks_p.append((None, 0, count))
                    continue
                c, acc, ld = points
                F = self.mass * (acc - ca.repmat(gravity, 1, count))
                moment = ca.cross(c - ca.repmat(refs[:, p], 1, count), F, 1) + (0 if ld is None else ld)
                y = ca.vertcat(F, moment) / self.weight  # Shape (6, points)
                if st.fixed_rows:
                    r = ca.mtimes(ca.DM(wcms[p]), y)  # Shape (k, points)
                else:  # slot j of point i: Σ_c W[c][j, i] y[c, i], W[c] one (slots, points) block each
                    r = sum(ca.reshape(par[c * n * count: (c + 1) * n * count], n, count) * ca.repmat(y[c, :], n, 1)
                            for c in range(6))
                if robust:
                    r = r - s[p]
                # the solve sets each slot's bound (0, or -inf when empty)
                blocks_p.append((constrain(r, 0.0, NO_BOUND), n, count))
            self._row_blocks.append(blocks_p)
        if s is not None:
            cost -= w_s * ca.sum1(s)
        self.blocks, self.params = blocks, params
        self.nx = sum(int(np.prod(b[1])) for b in blocks.values())
        self.np = sum(q[1] for q in params.values())
        self._lbg0, self._ubg0 = np.concatenate(lbg), np.concatenate(ubg)
        x, pv = ca.vertcat(*parts), ca.vertcat(*pparts)
        self._nlp = {"x": x, "p": pv, "f": cost, "g": ca.vertcat(*g)}
        self.ng = int(self._nlp["g"].shape[0])

    # -- pieces of x -----------------------------------------------------------------------------

    def unpack(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """The named blocks of x, each in its variable's shape (C: (3, K + 1), α_p: (generators, N + 1), ...)."""
        out = {}
        for name, (offset, shape) in self.blocks.items():
            size = int(np.prod(shape))
            block = np.asarray(x[offset: offset + size], dtype=float).reshape(-1)
            out[name] = block.reshape(shape[::-1]).T if len(shape) == 2 else block
        return out

    def pack(self, values: dict, default: float = 0.0) -> np.ndarray:
        """The x (or bound) vector from named blocks in their variables' shapes (the others `default`)."""
        x = np.full(self.nx, default)
        for name, value in values.items():
            offset, shape = self.blocks[name]
            size = int(np.prod(shape))
            v = np.broadcast_to(np.asarray(value, dtype=float), shape)
            x[offset: offset + size] = v.T.reshape(-1) if len(shape) == 2 else v
        return x

    def parameters(self, durations, references, rows=None, sample_rows=None, cuts=None) -> np.ndarray:
        """The parameter vector: durations (unless free), each phase's reference, the row and cut slots.

        Args:
            durations: Shape (P,), seconds.
            references: Shape (P, 3).
            rows: Per phase, Shape (N + 1, slots, 6): each knot's slot rows (zeros where empty).
            sample_rows: Per phase, Shape (N between, sample slots, 6): the same at the samples.
            cuts: Per phase, Shape (m, 4): its half-spaces (n, b), m at most its cut slots.
        """
        p = np.zeros(self.np)
        if "T" in self.params:
            o, n = self.params["T"]
            p[o: o + n] = durations
        o, n = self.params["refs"]
        p[o: o + n] = np.asarray(references, dtype=float).reshape(-1)
        for q, block in enumerate(rows or []):
            name = f"W{q}"
            if name in self.params and self.structure.slots[q]:
                o, n = self.params[name]
                p[o: o + n] = _component_blocks(block)
        for q, block in enumerate(sample_rows or []):
            name = f"S{q}"
            if name in self.params:
                o, n = self.params[name]
                p[o: o + n] = _component_blocks(block)
        for q, block in enumerate(cuts or []):
            name = f"H{q}"
            if name in self.params:
                o, n = self.params[name]
                slots = np.tile([0.0, 0.0, 0.0, 1.0], (n // 4, 1))
                slots[: len(block)] = block
                p[o: o + n] = slots.reshape(-1)
        return p

    def row_bounds(self, active, sample_active=None) -> tuple[np.ndarray, np.ndarray]:
        """lbg, ubg with each slot on (bound 0) where `active` says so, off (-inf) elsewhere.

        Args:
            active: Per phase, Shape (N + 1, slots) booleans for its knots.
            sample_active: Per phase, Shape (N between, sample slots) for its samples.
        """
        lbg, ubg = self._lbg0.copy(), self._ubg0.copy()
        for p, blocks in enumerate(self._row_blocks):
            for (offset, n, points), on in zip(blocks, (active[p] if active else None,
                                                         sample_active[p] if sample_active else None), strict=True):
                if n and on is not None:
                    lbg[offset: offset + n * points] = np.where(on.reshape(-1), 0.0, -NO_BOUND)
        return lbg, ubg

    # -- solving ---------------------------------------------------------------------------------

    def solver(self, warm: bool, max_iterations: int = 1000):
        """The IPOPT solver (cold: a standard start; warm: primal-dual warm start), made once each."""
        key = (warm, max_iterations)
        if key not in self._solvers:
            options = {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes",
                       "ipopt.max_iter": max_iterations, "ipopt.tol": 1e-8}
            if warm:
                options.update({"ipopt.warm_start_init_point": "yes", "ipopt.mu_init": 1e-6,
                                "ipopt.warm_start_bound_push": 1e-9, "ipopt.warm_start_mult_bound_push": 1e-9,
                                "ipopt.warm_start_slack_bound_push": 1e-9})
            options.update({f"ipopt.{k}": v for k, v in self._ipopt.items()})
            self._solvers[key] = self.ca.nlpsol("com_plan", "ipopt", self._nlp, options)
        return self._solvers[key]


def _component_blocks(rows: np.ndarray) -> np.ndarray:
    """Slot rows Shape (points, slots, 6) as the NLP reads them.

    For each of the 6 components a (slots, points) block, column-major (point by point).
    """
    return np.concatenate([rows[:, :, c].reshape(-1) for c in range(6)])
