"""Steps 1 and 4: from contact models to the object's displacement set, by rules only.

`derive(hand, rules)` is a pure function returning a Derivation; it prints
nothing. Serial reduction rewrites each finger's product, palm to fingertip,
with the product rules (absorption, insertion, generation); parallel reduction
intersects finger constraints two at a time with the intersection rules, and
where none applies to two constraints that begin with the same subgroup H, with
the common-factor rule (H·A) ∩ (H·B) = H·((H·A) ∩ B) and then the rules on the
inner intersection; where no pair reduces, with a rule of k ≥ 3 parts on k of the
constraints. Where no rule reduces an intersection, the intersection
stays (inside a product, or as the result), marked unresolved, with its
dimension from the numeric certificate: never a guess.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations, permutations

from ..algebra import instances as lattice
from ..algebra.terms import IDENTITY, Meet, Sub, Term, factors, has_meet, meet, order, product
from ..hand.catalog import contact_names, load_contacts
from ..hand.couplings import active_couplings
from ..hand.model import Hand
from ..rulebook.conditions import Context, Positions
from ..rulebook.files import rule_set
from ..rulebook.ruleset import Rule
from .graph import OBJECT, PALM, ConstraintGraph, record_parallel, span
from .hand_terms import contact_term, finger_term, finite_contact_term
from .matching import (
    _NotApplicable,
    conditions_hold,
    cost,
    hand_context,
    instantiate,
    match_whole,
    match_word,
    normalize,
)
from .reduction import graph_reduce
from .schedule import SCHEDULE, Schedule
from .steps import Derivation, RuleCount, Status, Steps, Unkept, cite


@dataclass(frozen=True)
class Rewrite:
    rule: Rule
    window: Term
    replaced: Term
    result: Term
    assumptions: tuple[str, ...]


@dataclass(frozen=True)
class PairStep:
    """One step of the reduction of a pair: the rule, the whole term it gives, why."""

    rule: Rule
    result: Term
    assumptions: tuple[str, ...]
    note: str = ""


class Engine:
    """One run of the rules over one hand: its knowledge base, its rule set and schedule,
    its memo of reduced pairs (step 5 asks the same pairs many times), and the counts of
    what each rule was tried on. Nothing is shared between engines. A learned rule's
    `general(…)` is decided from the knowledge base and recorded as an assumption of its step,
    which the certificate checks (`rulebook.conditions`)."""

    def __init__(self, hand: Hand | None, rules=None, schedule: Schedule = SCHEDULE, ctx: Context | None = None,
                 positions: Positions | None = None):
        self.hand = hand
        self.rules = rule_set(rules)
        self.schedule = schedule
        if ctx is None:
            if hand is None:
                raise ValueError("an Engine needs a hand, or the context of its names")
            ctx = hand_context(hand, positions)
        self.ctx = ctx
        self.memo: dict = {}
        self.counts: dict[str, RuleCount] = {}
        self.parallels = 0  # the parallel reductions of the derivation under way

    def _count(self, rule: Rule) -> RuleCount:
        c = self.counts.get(rule.id)
        if c is None:
            c = self.counts[rule.id] = RuleCount()
        return c

    def apply(self, rule: Rule, b: dict) -> tuple[Term, tuple[str, ...]] | None:
        """A matched rule's result (directions in normal form) and the assumptions it needs,
        or None when a side condition fails or the result cannot be written."""
        assumptions = conditions_hold(rule, b, self.ctx, self._count(rule))
        if assumptions is None:
            return None
        try:
            return normalize(instantiate(rule.rhs, b), self.ctx), assumptions
        except _NotApplicable:
            return None

    def normalize(self, t: Term) -> Term:
        return normalize(t, self.ctx)

    def lattice_product(self, a: Term, b: Term):
        """(fact, subgroup, assumptions) where the lattice says the product set a·b is a subgroup
        (two subgroups; or S2 beside a subgroup that holds it), else None. Memoised."""
        key = ("·", a, b)
        if key not in self.memo:
            hit = None
            if isinstance(a, Sub) and isinstance(b, Sub):
                if a.is_subgroup and b.is_subgroup:
                    ans = lattice.product(a, b, self.ctx)
                    if ans is not None and ans.term is not None:
                        hit = (ans.fact, self.normalize(ans.term), ans.assumptions)
                else:
                    for x, k in ((a, b), (b, a)):
                        facts = lattice.within(x, k, self.ctx) if k.is_subgroup else None
                        if facts:
                            hit = (facts[0], k, ())
                            break
            self.memo[key] = hit
        return self.memo[key]

    def lattice_meet(self, a: Term, b: Term):
        """(fact, a ∩ b, assumptions) where the lattice reduces the intersection: two subgroups,
        a set with itself, {I} with a set, a set inside a subgroup (each of its factors); else
        None."""
        if a == b:
            return lattice.LAWS["idempotence"], a, ()
        if IDENTITY in (a, b):
            return lattice.LAWS["identity"], IDENTITY, ()
        if isinstance(a, Sub) and isinstance(b, Sub) and a.is_subgroup and b.is_subgroup:
            ans = lattice.meet(a, b, self.ctx)
            return None if ans is None or ans.term is None else (ans.fact, self.normalize(ans.term), ans.assumptions)
        for x, k in ((a, b), (b, a)):
            facts = lattice.within(x, k, self.ctx) if isinstance(k, Sub) and k.is_subgroup else None
            if facts:
                return lattice.LAWS["whole" if k == Sub("D") else "within"], x, ()
        return None

    def product_rewrites(self, t: Term, families) -> list[Rewrite]:
        fs = factors(t)
        out = []
        if "lattice" in families:  # joins of two adjacent factors, wherever they stand
            for i in range(len(fs) - 1):
                hit = self.lattice_product(fs[i], fs[i + 1])
                if hit is not None:
                    fact, k, assumptions = hit
                    out.append(Rewrite(fact, product(fs[i], fs[i + 1]), k, product(*fs[:i], k, *fs[i + 2 :]),
                                       assumptions))
        index = self.rules.index("product", tuple(families))
        for i in range(len(fs)):
            f = fs[i]
            head = f.kind if isinstance(f, Sub) else "?"
            for _, r in index.get(head, []) + index.get(None, []):
                pats = factors(r.lhs)
                k = len(pats)
                if i + k > len(fs):
                    continue
                count = self._count(r)
                count.tried += 1
                b = match_word(pats, fs[i : i + k], {}, self.ctx)
                if b is None:
                    continue
                count.matched += 1
                applied = self.apply(r, b)
                if applied is None:
                    continue
                rhs, assumptions = applied
                window = product(*fs[i : i + k])
                out.append(Rewrite(r, window, rhs, product(*fs[:i], rhs, *fs[i + k :]), assumptions))
        return out

    def simplify(self, d: Steps, label: str, t: Term, premise: int | None) -> tuple[Term, int | None]:
        """Rewrite t with the schedule's product rules while that makes it simpler; record each step."""
        sch = self.schedule
        last = premise
        for _ in range(sch.budget):
            best = None
            for rw in self.product_rewrites(t, sch.simplify):
                if cost(rw.result) < cost(t) and (best is None or (cost(rw.result), rw.rule.id)
                                                  < (cost(best[-1].result), best[-1].rule.id)):
                    best = [rw]
            if best is None:
                # A lookahead rewrite makes the word longer; take it only if a rule then makes it simpler.
                for ins in self.product_rewrites(t, sch.lookahead):
                    for rw in self.product_rewrites(ins.result, sch.simplify):
                        if cost(rw.result) < cost(t) and (best is None or (cost(rw.result), ins.rule.id, rw.rule.id)
                                                          < (cost(best[-1].result), best[0].rule.id, best[-1].rule.id)):
                            best = [ins, rw]
            if best is None:
                return t, last
            for rw in best:
                s = cite(d, rw.rule).add(label=label, lhs=t, rhs=rw.result, relation="=", rule=rw.rule.id,
                          premises=tuple(p for p in (last,) if p), assumptions=rw.assumptions,
                          note=f"{rw.window} = {rw.replaced}", window=rw.window, replaced=rw.replaced)
                last, t = s.number, rw.result
        return t, last

    def intersect_pair(self, a: Term, b: Term):
        """The reduction of a ∩ b to a term without intersections, as (rule, result, assumptions),
        or None (the rule named is the first one taken). Memoised."""
        key = ("∩", a, b)
        if key not in self.memo:
            steps = self.pair_steps(a, b)
            if steps is None or has_meet(steps[-1].result):
                self.memo[key] = None
            else:
                self.memo[key] = (steps[0].rule, steps[-1].result, tuple(x for st in steps for x in st.assumptions))
        return self.memo[key]

    def pair_steps(self, a: Term, b: Term) -> tuple[PairStep, ...] | None:
        """How a ∩ b reduces: by the schedule's `intersect` families in order. A rule whose
        result holds an intersection inside a product (the common factor: H·((H·A) ∩ B)) is
        followed by the reduction of that inner intersection, if a rule reduces it (if none
        does, it stays inside the product). None when nothing applies. Memoised."""
        key = ("∩ steps", a, b)
        out: tuple[PairStep, ...] | None = self.memo.get(key, ())  # () is never a result: one look-up
        if out != ():
            return out
        out = None
        for families in self.schedule.intersect:
            hit = self._intersect_pair(a, b, families)
            if hit is None:
                continue
            rule, result, assumptions = hit
            fs = factors(result)
            at = next((i for i, f in enumerate(fs) if isinstance(f, Meet) and len(f.parts) == 2), None)
            out = (PairStep(rule, result, assumptions, "the common factor comes out" if at is not None else ""),)
            # The inner intersection has one factor fewer than a ∩ b: the recursion ends.
            part = fs[at] if at is not None else None
            inner = self.pair_steps(*part.parts) if isinstance(part, Meet) else None
            if inner and at is not None:
                out += tuple(PairStep(st.rule, self.normalize(product(*fs[:at], st.result, *fs[at + 1 :])),
                                      st.assumptions, f"inside: {fs[at]} = {st.result}") for st in inner)
            break
        self.memo[key] = out
        return out

    def _intersect_pair(self, a: Term, b: Term, families):
        """The first rule of `families` in table order that reduces a ∩ b, else the lattice (if
        "lattice" is among them): the shipped rules say only what the lattice cannot, so a rule
        that applies before it is a user's, taken as the table order says."""
        hit = self._rule_pair(a, b, families)
        if hit is None and "lattice" in families:
            hit = self.lattice_meet(a, b)
        return hit

    def _rule_pair(self, a: Term, b: Term, families):
        index = self.rules.index("meet", tuple(families))
        heads = {None} | {_head_kind(t) for t in (a, b)}
        candidates = sorted({nr for h in heads for nr in index.get(h, [])}, key=lambda nr: nr[0])
        for _, r in candidates:  # in table order: the first rule that applies is taken
            if len(r.lhs.parts) != 2:
                continue  # a rule of three parts or more: `intersect_group`
            pa, pb = r.lhs.parts
            count = self._count(r)
            for x, y in ((a, b), (b, a)):
                count.tried += 1
                bind_ = match_whole(pa, x, {}, self.ctx)
                bind_ = bind_ if bind_ is None else match_whole(pb, y, bind_, self.ctx)
                if bind_ is None:
                    continue
                count.matched += 1
                applied = self.apply(r, bind_)
                if applied is not None:
                    return r, *applied
        return None

    def intersect_group(self, ts: tuple[Term, ...]):
        """The reduction of t1 ∩ t2 ∩ … ∩ tk (k ≥ 3) by a rule of k parts, each part matching
        one of the terms in some order, as (rule, result, assumptions); or None. The first
        rule in table order that applies is taken, in the schedule's intersection families."""
        key = ("∩k", ts)
        if key in self.memo:
            return self.memo[key]
        hit = None
        families = tuple(f for fs in self.schedule.intersect for f in fs)
        index = self.rules.index("meet", families)
        heads = {None} | {_head_kind(t) for t in ts}
        candidates = sorted({nr for h in heads for nr in index.get(h, [])}, key=lambda nr: nr[0])
        for _, r in candidates:
            if len(r.lhs.parts) != len(ts):
                continue
            count = self._count(r)
            for perm in permutations(ts):
                count.tried += 1
                b: dict | None = {}
                for pat, t in zip(r.lhs.parts, perm):
                    b = match_whole(pat, t, b, self.ctx) if b is not None else None
                    if b is None:
                        break
                if b is None:
                    continue
                count.matched += 1
                applied = self.apply(r, b)
                if applied is not None:
                    hit = (r, *applied)
                    break
            if hit is not None:
                break
        self.memo[key] = hit
        return hit

    def serial_reduce(self, d: Derivation, f, locked: frozenset[str]) -> tuple[str, Term, int | None]:
        """Serial reduction of one finger, palm to fingertip: (label, constraint, last step)."""
        label = f"S{f.name}"
        raw = finger_term(f, locked, finite=True)  # a contact's finite model (hand_terms.FINITE_CONTACTS)
        coupled = [c for c in active_couplings(d.hand, locked) if any(a.name in c[1] for a in f.axes())]
        note = f"finger {f.name}: its joints{' (locked axes become {I})' if locked else ''} and its contact, in series"
        if coupled:
            d.relation = "⊆"
            note += ("; coupled (" + "; ".join(c[0] for c in coupled) + "), so its set is only contained in"
                     " the uncoupled chain's, an outer bound")
        first, t, last = self.in_series(d, label, raw, note, "⊆" if coupled else "=")
        d.fingers[f.name] = t
        if d.graph is not None:
            d.graph.reduce("serial", label, PALM, OBJECT, t, span(first, last), (f.name,),
                           tuple(e.id for e in d.graph.of(f.name)), "⊆" if coupled else "=", f.name)
        return label, t, last

    def in_series(self, d: Derivation, label: str, raw: Term, note: str, relation: str = "=",
                  premises: tuple[int, ...] = ()) -> tuple[int, Term, int | None]:
        """A serial reduction's steps: the product as written, its directions by their parallel
        class, then the product rules: (its first step, the reduced term, its last step)."""
        s = d.add(label=label, lhs=raw, rhs=raw, relation=relation, rule="serial", note=note, premises=premises)
        last: int | None = s.number
        norm = self.normalize(raw)
        if norm != raw:
            last = d.add(label=label, lhs=raw, rhs=norm, relation="=", rule="relations", premises=(last,),
                         note="directions written by their parallel class, from the declared relations").number
        t, last = self.simplify(d, label, norm, last)
        return s.number, t, last

    def parallel_reduce(self, d: Derivation, reduced: list[tuple[str, Term, int | None]], source: str = PALM,
                        target: str = OBJECT) -> int | None:
        """Intersect finger constraints (of a graph: the constraints between two bodies), each
        reduction as `next_reduction` chooses it in the canonical order of the constraints (so
        that the result does not depend on the order of the fingers), each result simplified.
        Sets d.result and d.status; returns the last step's number."""
        count = self.parallels
        reduced = list(reduced)
        while len(reduced) > 1:
            reduced.sort(key=lambda x: (order(x[1]), x[0]))
            found = self.next_reduction(tuple(r[1] for r in reduced))
            if found is None:
                break
            members, steps = found
            count += 1
            label = f"P{count}"
            taken = [reduced[k] for k in members]
            lhs: Term = Meet(tuple(r[1] for r in taken))
            premises: tuple = tuple(r[2] for r in taken)
            first = len(d.steps) + 1
            for k, st in enumerate(steps):
                note = " ∩ ".join(r[0] for r in taken) + (f"; {st.note}" if st.note else "") if k == 0 else st.note
                s = cite(d, st.rule).add(label=label, lhs=lhs, rhs=st.result, relation="=", rule=st.rule.id,
                                          premises=premises, assumptions=st.assumptions, note=note)
                lhs, premises = st.result, (s.number,)
            t, last = self.simplify(d, label, steps[-1].result, s.number)
            record_parallel(d, "parallel", label, t, first, last, tuple(r[0] for r in taken), source, target)
            reduced = [r for k, r in enumerate(reduced) if k not in members] + [(label, t, last)]
        self.parallels = count
        if len(reduced) == 1:
            d.result = reduced[0][1]
            if has_meet(d.result):
                d.status = Status.UNRESOLVED  # an intersection inside the product that no rule reduces
            return reduced[0][2]
        d.result = meet(*(r[1] for r in reduced))
        d.status = Status.UNRESOLVED
        label = "P" if (source, target) == (PALM, OBJECT) else f"P{count + 1}"  # inside a graph: one more
        self.parallels += label != "P"
        s = d.add(label=label, lhs=d.result, rhs=d.result, relation="=", rule="unreduced",
                  premises=tuple(r[2] for r in reduced),
                  note="no rule reduces this intersection; it is kept as it is, with its dimension from the certificate")
        record_parallel(d, "unreduced", label, d.result, s.number, s.number, tuple(r[0] for r in reduced), source, target)
        return s.number

    def next_reduction(self, ts: tuple[Term, ...]) -> tuple[tuple[int, ...], tuple[PairStep, ...]] | None:
        """The next reduction of constraints ts (in the canonical order): which of them, and its
        steps. A pair that reduces to a term without intersections is taken first; only where
        there is none, a pair whose common factor comes out around an inner intersection no rule
        reduces; only where no pair reduces, the first k of them (k ≥ 3, fewest first) that a
        rule of k parts reduces. None where nothing reduces."""
        partial = None  # the first pair whose result keeps an inner intersection
        for i, j in combinations(range(len(ts)), 2):
            steps = self.pair_steps(ts[i], ts[j])
            if steps is not None:
                if not has_meet(steps[-1].result):
                    return (i, j), steps
                partial = partial or ((i, j), steps)
        if partial is not None:
            return partial
        for k in range(3, len(ts) + 1):
            if k not in self._arities():
                continue
            for members in combinations(range(len(ts)), k):
                hit = self.intersect_group(tuple(ts[m] for m in members))
                if hit is not None:
                    return members, (PairStep(*hit),)
        return None

    def _arities(self) -> frozenset[int]:
        """The numbers of parts (≥ 3) of the rule set's intersection rules, in the schedule's families."""
        key = ("arities",)
        if key not in self.memo:
            families = tuple(f for fs in self.schedule.intersect for f in fs)
            index = self.rules.index("meet", families)
            self.memo[key] = frozenset(len(r.lhs.parts) for rs in index.values() for _, r in rs if len(r.lhs.parts) > 2)
        return self.memo[key]

    def reduce(self, ts: tuple[Term, ...]) -> Term:
        """What `parallel_reduce` derives from constraints ts, without recording its steps: the
        same reductions, in the same order, each result simplified; the intersection of what
        no rule reduces. Memoised on each set of constraints it passes through, so that step 5,
        which asks it of many combinations of the fingers' constraints, shares the work."""
        state = tuple(sorted(ts, key=order))
        key = ("∥", state)
        hit = self.memo.get(key)
        if hit is None:
            found = self.next_reduction(state) if len(state) > 1 else None
            if found is None:
                hit = meet(*state)
            else:
                members, steps = found
                rest = tuple(t for k, t in enumerate(state) if k not in members)
                hit = self.reduce(rest + (self.simplified(steps[-1].result),))
            self.memo[key] = hit
        return hit

    def simplified(self, t: Term) -> Term:
        """What `simplify` rewrites t to, without recording the steps. Memoised."""
        key = ("simplified", t)
        if key not in self.memo:
            self.memo[key] = self.simplify(Unkept(), "", t, None)[0]
        return self.memo[key]

    def present(self, t: Term) -> tuple[Rewrite | None, Term]:
        """The final result in the paper's minimal form, where a rule of the schedule's `present`
        families gives one (the first that applies): (the rewrite or None, the term)."""
        for rw in self.product_rewrites(t, self.schedule.present):
            return rw, rw.result
        return None, t

    def derive(self, locked: frozenset[str] = frozenset()) -> Derivation:
        hand = self.hand
        if hand is None:
            raise ValueError("an Engine without a hand simplifies terms, it derives nothing")
        self.counts = {}  # this derivation's work (a memoised pair is not tried again)
        self.parallels = 0  # parallel reductions so far: P1, P2, …
        graph = ConstraintGraph.written(hand)
        d = Derivation(hand=hand, locked=locked, rule_counts=self.counts, graph=graph)
        catalog = contact_names(load_contacts())

        # Step 1: contact models
        for f in hand.fingers:
            c = f.contact
            entry = catalog[c.type]
            model = finite_contact_term(c)
            finite = "" if model == contact_term(c) else (
                f"; on a planar object face the finite set is {model} (turn about {c.name}, then slide the turned face"
                f" in its plane); the catalog's {contact_term(c)} is its first-order equivalent")
            d.add(label=f"contact {c.name}", lhs=model, rhs=model, relation="=", rule="contact",
                  note=f"{entry.name}: {entry.fingertip} fingertip, {entry.object} object, friction {entry.friction}; "
                       f"{entry.source}{finite}")

        if hand.serial:
            reduced = [self.serial_reduce(d, f, locked) for f in hand.fingers]
            last = self.parallel_reduce(d, reduced)
        else:  # any graph of bodies: Hervé's reduction in the order the graph allows
            last = graph_reduce(self, d, locked)

        # Presentation: the paper's minimal form of the final set, when a rule gives one.
        rw, t = self.present(d.result) if d.result is not None else (None, None)
        if rw is not None and t is not None:
            s = cite(d, rw.rule).add(label="result", lhs=d.result, rhs=t, relation="=", rule=rw.rule.id,
                      premises=(last,), assumptions=rw.assumptions, note=f"{rw.window} = {rw.replaced}",
                      window=rw.window, replaced=rw.replaced)
            d.result = t
            graph.present(t, s.number)
        return d


def _head_kind(t: Term) -> str | None:
    f = factors(t)[0]
    return f.kind if isinstance(f, Sub) else None


def derive(hand: Hand, rules=None, locked: frozenset[str] = frozenset()) -> Derivation:
    """The derivation of the hand's displacement set (with `locked` axes, of what escapes
    them), by the rules only; a fresh Engine each call."""
    return Engine(hand, rules).derive(locked)
