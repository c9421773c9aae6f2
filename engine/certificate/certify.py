"""The numeric certificate: independent ground truth for what dexgroup claims.

At a witness geometry (random, satisfying the relations and nothing more) the
hand-object system is a closed chain: each finger's joints and contact
equivalent, from the palm to the object. The object's twists at the grasp are
the intersection of the fingers' spans; the dimension of its displacement set
near the grasp, and whether the grasp is a branch point, come from the local
analysis of `higher_order` (first order, then Lie brackets at second order and
beyond), which decides without sampling. Only where it cannot decide is the
configuration variety surveyed by Gauss–Newton projection of random
perturbations, and the report says so. Ranks come from SVD with relative
tolerance `lie.RANK_RTOL`; every number is computed for several seeds and
reported as unstable, with the reason, where they disagree.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..algebra.terms import Term, meet, product
from ..derivation.hand_terms import contact_term, finger_term, inverse, part_term
from ..errors import DexgroupError
from ..hand.bodies import PALM, Arc, links, series_parallel, walks
from ..hand.model import Contact, Hand
from ..threads import single_threaded
from . import lie
from .chains import ClosedChain, chain
from .coupling import finger_rows, fixed_axes, parameter_map
from .higher_order import Local, analyze_chains, describe_span
from .numeric import SURVEY_SCALE
from .verdicts import LocalVerdict
from .witness import Witness, make_witness

SEEDS = (0, 1, 2)


SURVEY_POINTS = 8


@dataclass
class SeedReport:
    seed: int
    tangent_dim: int  # object twists at the grasp
    finite_dim: int  # object twists at generic configurations near it
    survey_dims: list[int]
    chain_mobility_grasp: int
    chain_mobility: int
    idle: dict[str, int]  # finger -> joint motions that leave the object still
    grasp_classes: dict[str, int]  # class -> dimension of its null space
    local: Local | None = None  # the higher-order local analysis at the grasp
    sampled: bool = False  # finite_dim from the survey, because the local analysis did not decide


@dataclass
class Certificate:
    hand: Hand
    seeds: list[SeedReport]
    locked: frozenset[str] = frozenset()
    unstable: list[str] = field(default_factory=list)

    def value(self, name: str):
        values = [getattr(s, name) for s in self.seeds]
        return values[0]

    @property
    def tangent_dim(self) -> int:
        return self.value("tangent_dim")

    @property
    def finite_dim(self) -> int:
        return self.value("finite_dim")

    @property
    def local(self) -> Local | None:
        return self.seeds[0].local

    @property
    def singular(self) -> bool:
        """More twists at the grasp than the set has nearby: first-order motions that are not finite."""
        return self.tangent_dim > self.finite_dim

    @property
    def branch_point(self) -> bool:
        """Several branches meet at the grasp (or one conical one), as the local analysis shows;
        where it did not decide, the survey's test (a larger tangent space at the grasp)."""
        if self.local is not None and self.local.decided:
            return self.local.verdict in (LocalVerdict.BRANCH_POINT, LocalVerdict.CONE)
        return self.singular

    def local_lines(self) -> list[str]:
        """The local analysis in words, tangents named by the hand's geometry (at the first
        seed's witness), and why any quantity is unstable. Empty where the grasp is regular."""
        L = self.local
        regular = L is not None and L.verdict in (LocalVerdict.FINITE, LocalVerdict.RIGID_FIRST_ORDER) and L.order == 1
        if L is None or (regular and not self.singular and not self.unstable):
            return []
        w = make_witness(self.hand, self.seeds[0].seed)
        out = [f"at the grasp: {L.describe()}"]
        if L.verdict in (LocalVerdict.BRANCH_POINT, LocalVerdict.CONE):
            named = sorted((b.dim, describe_span(b.tangent, w)) for b in L.branches)  # an order the seeds share
            out += [f"  branch {i}: dimension {d}, tangent to {names}" for i, (d, names) in enumerate(named, 1)]
        elif L.verdict == LocalVerdict.FINITE and L.order > 1:
            out.append(f"  tangent to {describe_span(L.branches[0].tangent, w)}")
        elif L.verdict == LocalVerdict.RIGID and L.tangent_dim:
            cc = closed_chain(self.hand, w, self.locked)
            T = cc.object_tangent(np.zeros(cc.n))
            out.append(f"  first-order object twists {describe_span(T, w)}, finite to first order only")
        if any(r.sampled for r in self.seeds):
            out.append("  so the dimension near the grasp comes from the survey of nearby configurations")
        out += [f"  unstable {name}: {why}" for name, why in self.explain().items()]
        return out

    def explain(self) -> dict[str, str]:
        """Why each unstable quantity differs between seeds, in words."""
        out = {}
        for name in self.unstable:
            per_seed = []
            for r in self.seeds:
                how = r.local.describe() if r.local is not None else ""
                if r.sampled:
                    how += f"; so sampled nearby, object dims {r.survey_dims}"
                value = "" if name == "verdict" else f"{name} {getattr(r, name)}, "
                per_seed.append(f"seed {r.seed}: {value}{how}")
            out[name] = "; ".join(per_seed)
        return out

    @property
    def chain_mobility(self) -> int:
        return self.value("chain_mobility")

    def summary(self) -> dict:
        s = self.seeds[0]
        return {
            "tangent_dim": self.tangent_dim,
            "finite_dim": self.finite_dim,
            "branch_point": self.branch_point,
            "chain_mobility": self.chain_mobility,
            "idle": s.idle,
            "grasp_classes": s.grasp_classes,
            "singular": self.singular,
            "local": self.local.to_json() if self.local is not None else None,
            "sampled": any(r.sampled for r in self.seeds),
            "seeds": [r.seed for r in self.seeds],
            "unstable": self.unstable,
            "unstable_why": self.explain(),
        }


def object_term(hand: Hand, locked: frozenset[str] = frozenset()) -> Term:
    """S₁ ∩ S₂ ∩ …: the object's displacement set, unreduced; of a graph of bodies, its products
    and intersections as the graph's series and parallel parts write it, no rule applied."""
    if hand.serial:
        return meet(*(finger_term(f, locked, finite=True) for f in hand.fingers))
    arcs: list[Arc[Term]] = [Arc(x.source, x.target, part_term(x.part, locked, finite=True)) for x in links(hand)]

    def walked(walk) -> list[Term]:
        return [a.value if forward else inverse(a.value) for a, forward in walk]

    left = series_parallel(arcs, lambda walk, *_: product(*walked(walk)), lambda walk, *_: meet(*walked(walk)))
    if len(left) != 1:  # (the derivation gives an outer bound, the certificate the graph's own numbers)
        raise DexgroupError(f"the graph of hand \"{hand.name}\" is not series-parallel: no term writes the object's"
                            " set to compare with", path=hand.path, label="not-series-parallel")
    return left[0].value if left[0].source == PALM else inverse(left[0].value)


def closed_chain(hand: Hand, w: Witness, locked: frozenset[str] = frozenset()) -> ClosedChain:
    """The hand-object closed chain; coupled joints move together (coupling.py), exactly."""
    if not hand.serial:
        return graph_chain(hand, w, locked)
    fixed = fixed_axes(hand, locked)
    chains = [chain(finger_term(f, fixed, finite=True), w) for f in hand.fingers]
    rows = [finger_rows(f, fixed, C.shape[0]) for f, C in zip(hand.fingers, chains)]
    return ClosedChain(chains, parameter_map(hand, rows, fixed))


def graph_chain(hand: Hand, w: Witness, locked: frozenset[str] = frozenset()) -> ClosedChain:
    """The closed chain of any graph of bodies: its walks from the palm to the object (one more
    than its loops, `hand.bodies.walks`), each link's parameters shared by every walk that takes
    it, a link walked back as its generators in reverse order, negated. The walks agreeing is
    every loop closing; coupled joints move together as in `closed_chain`."""
    fixed = fixed_axes(hand, locked)
    ls = links(hand)
    rows = [chain(part_term(x.part, fixed, finite=True), w) for x in ls]
    names = [_link_rows(x.part, fixed, C.shape[0]) for x, C in zip(ls, rows)]
    column = np.cumsum([0] + [C.shape[0] for C in rows])
    chains, used = [], []
    for walk in walks(hand):
        parts, cols = [], []
        for i, forward in walk:
            k = list(range(column[i], column[i + 1]))
            parts.append(rows[i] if forward else -rows[i][::-1])
            cols += k if forward else k[::-1]
        chains.append(np.vstack(parts) if parts else np.zeros((0, 6)))
        used += cols
    P = np.zeros((len(used), column[-1]))
    P[np.arange(len(used)), used] = 1.0
    M = parameter_map(hand, [[r for n in names for r in n]], fixed)
    return ClosedChain(chains, P if M is None else P @ M)


def link_rows(hand: Hand, w: Witness) -> list[tuple[int, int, bool]]:
    """Where each link of links(hand) first stands among `graph_chain`'s rows (no axis locked):
    (its first row in the chains' rows taken one after another, its number of rows, whether it
    is walked forward there; walked back, its rows stand in reverse order)."""
    sizes = [chain(part_term(x.part, finite=True), w).shape[0] for x in links(hand)]
    out: dict[int, tuple[int, int, bool]] = {}
    k = 0
    for walk in walks(hand):
        for i, forward in walk:
            out.setdefault(i, (k, sizes[i], forward))
            k += sizes[i]
    return [out[i] for i in range(len(sizes))]


def _link_rows(part, locked: frozenset[str], total: int) -> list[str | None]:
    """The axis of each generator row of a link's term (None: a contact's, a spherical joint's)."""
    if isinstance(part, Contact):
        return [None] * total
    out: list[str | None] = [a.name for a in part.axes() if a.name not in locked]
    return out + [None] * (total - len(out))


def object_tangent(hand: Hand, w: Witness, locked: frozenset[str] = frozenset()) -> np.ndarray:
    """The object's twists at the grasp: the tangent space of its displacement set there."""
    cc = closed_chain(hand, w, locked)
    return cc.object_tangent(np.zeros(cc.n))


def _hand_jacobians(hand: Hand, w: Witness, locked: frozenset[str]):
    """Per finger: the joints' spatial twists (6×qᵢ) and the contact's allowed twists."""
    out = []
    for f in hand.fingers:
        full = chain(finger_term(f, locked), w)
        allowed = chain(contact_term(f.contact), w)
        joints = full[: full.shape[0] - allowed.shape[0]]
        out.append((joints.T, allowed.T))
    return out


def grasp_classes(hand: Hand, w: Witness, locked: frozenset[str] = frozenset()) -> dict[str, int]:
    """Prattichizzo & Trinkle's classes from J (contacts × joints) and G (object × contacts).

    Each contact constrains the wrenches that annihilate its allowed relative
    twists; J and Gᵀ map joint and object twists onto those constrained components.
    """
    blocks, GT_rows = [], []
    for joints, allowed in _hand_jacobians(hand, w, locked):
        W = lie.null_space(allowed.T) if allowed.shape[1] else np.eye(6)  # constrained wrench basis
        blocks.append(W.T @ joints if joints.shape[1] else np.zeros((W.shape[1], 0)))
        GT_rows.append(W.T)
    n_c = sum(b.shape[0] for b in blocks)
    n_q = sum(b.shape[1] for b in blocks)
    J = np.zeros((n_c, n_q))
    r = c = 0
    for b in blocks:
        J[r : r + b.shape[0], c : c + b.shape[1]] = b
        r, c = r + b.shape[0], c + b.shape[1]
    GT = np.vstack(GT_rows)
    G = GT.T

    def nullity(A):
        return A.shape[1] - lie.rank(A)

    return {
        "redundant": nullity(J),  # N(J): joint motions that move no contact
        "indeterminate": nullity(GT),  # N(Gᵀ): object motions no contact resists
        "graspable": nullity(G),  # N(G): internal forces
        "defective": nullity(J.T),  # N(Jᵀ): contact forces the joints cannot resist
        "hyperstatic": nullity(np.vstack([J.T, G])),  # N(Jᵀ) ∩ N(G)
    }


def certify_seed(hand: Hand, seed: int, locked: frozenset[str] = frozenset(), witness: Witness | None = None) -> SeedReport:
    """The certificate at one witness: the seed's random one, or a given geometry
    (e.g. an imported hand's real joints at its grasp configuration)."""
    w = witness if witness is not None else make_witness(hand, seed)
    cc = closed_chain(hand, w, locked)
    zero = np.zeros(cc.n)
    tangent = cc.object_tangent(zero).shape[1]
    idle = {}  # per finger; a graph's walks share links, so none of them has its own idle motions
    for i, (f, C) in enumerate(zip([f.name for f in hand.fingers] if hand.serial else [], cc.chains)):
        if cc.params is None:
            idle[f] = C.shape[0] - lie.rank(C.T)
        else:  # over the parameters that move this finger
            M = cc.params[cc.offsets[i] : cc.offsets[i + 1]]
            M = M[:, np.any(M != 0, axis=0)]
            idle[f] = M.shape[1] - lie.rank(C.T @ M)
    local = analyze_chains(cc.chains, cc.params)
    dims: list[int] = []
    if local.decided and local.dim is not None:
        # The finite motions are decided at the grasp; the idle motions of each finger
        # (constant rank, so a fibre over its set) add to the chain's.
        finite = local.dim
        # (For `finite-image` the chain's set is not the object's: its own dimension, idle motions included.)
        chain_mob = local.chain_dim if local.chain_dim is not None else local.dim + sum(idle.values())
        if not hand.serial and local.chain_dim is None:  # the chain's own generic rank, nearby
            rng = np.random.default_rng(seed + 1000)
            samples = (cc.sample(rng, SURVEY_SCALE) for _ in range(SURVEY_POINTS))
            chain_mob = max([cc.chain_mobility(T) for T in samples if T is not None] or [cc.chain_mobility(zero)])
    else:
        rng = np.random.default_rng(seed + 1000)
        mobs: list[int] = []
        tries = 0
        while len(dims) < SURVEY_POINTS and tries < 4 * SURVEY_POINTS:
            tries += 1
            Theta = cc.sample(rng, SURVEY_SCALE)
            if Theta is not None:
                dims.append(cc.object_tangent(Theta).shape[1])
                mobs.append(cc.chain_mobility(Theta))
        finite = max(dims) if dims else tangent
        chain_mob = max(mobs) if mobs else cc.chain_mobility(zero)
    return SeedReport(
        seed=seed,
        tangent_dim=tangent,
        finite_dim=finite,
        survey_dims=dims,
        chain_mobility_grasp=cc.chain_mobility(zero),
        chain_mobility=chain_mob,
        idle=idle,
        grasp_classes=grasp_classes(hand, w, locked) if not hand.couplings and hand.serial else {},
        local=local,
        sampled=not local.decided,
    )


def _value(r: SeedReport, name: str):
    if name == "verdict":
        return r.local.key() if r.local is not None else None
    return getattr(r, name)


@single_threaded()
def certify(hand: Hand, seeds=SEEDS, locked: frozenset[str] = frozenset(), witness: Witness | None = None) -> Certificate:
    """The certificate at the seeds' witnesses, or at the one given `witness`."""
    reports = [certify_seed(hand, s, locked, witness) for s in (seeds if witness is None else (witness.seed,))]
    return Certificate(hand, reports, locked, unstable(reports))


def unstable(reports: list[SeedReport]) -> list[str]:
    """The quantities the seeds disagree on: a dimension, or the verdict (not the order the
    local analysis reached, `Local.key`)."""
    return [name for name in ("tangent_dim", "finite_dim", "chain_mobility", "idle", "grasp_classes", "verdict")
            if len({repr(_value(r, name)) for r in reports}) > 1]
