"""`dexgroup design`: the hand architectures whose object's set is a target, cheapest first.

The search runs in four stages, each in batches on the executor (`cluster`):

1. Fingers. Every finger of the vocabulary (`space.Vocabulary`) is surveyed at first order: a
   finger whose tangent space at the grasp does not contain the target's algebra is dropped,
   before any design is put together (the object's set lies in every finger's set). The others
   go into buckets by joints, contact simplicity, codimension and what they exclude when locked
   (`first_order`).
2. Combinations. Designs are multisets of fingers. Buckets combine only where the counts allow
   a design at first order (codimensions adding up to 6 − dim T, and, unless uncontrollable
   designs are asked for, the locked exclusions to dim T). Cost levels are taken in order:
   total joints, then total contact simplicity. When a level is first reached, its buckets'
   finger sets are derived by the rules, once (`work.finger_sets`); a finger that no
   intersection rule could take drops out.
3. Candidates. The designs of each level are derived, in a fixed order and in rounds of fixed
   size, whatever the number of workers (`work.evaluate`): the first-order checks, the
   object's set by the rules from the shared finger sets, and for those whose set is the
   target, the fewest actuators that control the object and one such scheme. Designs are
   ranked by (joints, actuators, contact simplicity, order found); among the designs listed,
   those of equal cost whose control is proved come before those whose control is only
   certified.
4. Certificates. The search stops once `limit` designs rank before anything not yet derived
   can (a design needs at least dim T actuators); those are analysed with their scheme as the
   `actuate` line, certificate included (`work.certify`), and reported only if the analysis
   proves the target and the certificate agrees. A design the analysis does not confirm is
   dropped and the search goes on.

Every step is deterministic: the same designs, in the same order, with any number of workers.
"""

from __future__ import annotations

import time
from collections import defaultdict
from dataclasses import dataclass, field
from itertools import combinations_with_replacement, product
from math import comb

from . import work
from .cluster import Executor
from .space import PALM, DesignSpec, FingerSpec, Vocabulary

ROUND = 96  # candidates derived per round (fixed: the rounds, and so the results, do not depend on the workers)
TASK = 12  # candidates per task
FINGER_TASK = 600  # fingers per task
NEVER = 10**6  # the actuators of a design no actuation controls, for ranking


@dataclass(frozen=True)
class Problem:
    target: str
    fingers: tuple[int, int] = (3, 3)
    vocabulary: Vocabulary = field(default_factory=Vocabulary)
    max_actuators: int | None = None
    limit: int = 10  # 0: every design
    uncontrollable: bool = False


@dataclass
class Design:
    spec: DesignSpec
    actuators: int | None  # the fewest that control the object; None: no actuation does
    scheme: tuple[str, ...]
    order: int  # the order in which the search found it (the last tie-break)
    check: dict = field(default_factory=dict)  # work.certify's report, once certified

    @property
    def joints(self) -> int:
        return self.spec.joints

    @property
    def contact_cost(self) -> int:
        return self.spec.contact_cost

    @property
    def control(self) -> int:
        """0 where the control is proved (or not known yet), 1 where the certificate alone shows
        it (certified, identified): among the designs listed, a proof ranks first at equal cost.
        Only the listing's order: which designs are certified is decided by `cost`, since
        preferring a proof over the whole of a level would certify every design of that level
        (hundreds at the issue's problem, minutes)."""
        escapes = self.check.get("escapes") if self.check else None
        return int(escapes is not None and escapes["status"] != "proved")

    @property
    def cost(self) -> tuple:
        return (self.joints, NEVER if self.actuators is None else self.actuators, self.contact_cost, self.order)

    @property
    def key(self) -> tuple:
        return (self.joints, NEVER if self.actuators is None else self.actuators, self.contact_cost, self.control,
                self.order)

    @property
    def hash(self) -> str:
        return self.spec.hash

    @property
    def certified(self) -> bool:
        c = self.check
        if not c or not c["target"] or c["status"] != "proved" or c["certificate"] != c["dim"]:
            return False
        return self.actuators is None or (c["escapes"] is not None and c["escapes"]["dim"] == 0 and c["escapes"]["ok"])


@dataclass
class Stats:
    fingers: int = 0  # finger architectures in the vocabulary
    fingers_pruned: int = 0  # dropped: their set cannot contain the target, or no rule takes it
    candidates: int = 0  # designs put together and checked
    pruned: int = 0  # designs up to the cost where the search stopped that were never derived
    derived: int = 0  # designs whose set the rules derived
    matched: int = 0  # … and found to be the target
    certified: int = 0
    rejected: int = 0  # matched, but the analysis with its certificate did not confirm it
    seconds: float = 0.0

    @property
    def per_second(self) -> float:
        return self.candidates / self.seconds if self.seconds else 0.0


@dataclass
class Result:
    problem: Problem
    designs: list[Design]
    stats: Stats
    complete: bool = True  # False: interrupted
    exhausted: bool = False  # every design of the space was looked at
    more: int = 0  # designs found beyond the limit (derived, not certified)
    where: str = "in this process"


def palm_directions(target) -> tuple[str, ...]:
    """The palm's directions a target names (the designs' axes may take them)."""
    from ..algebra.terms import Cross, Dir, args_of

    names = set()
    for a in args_of(target):
        if isinstance(a, Dir):
            names.add(a.name)
        elif isinstance(a, Cross):
            names.update((a.u, a.v))
    return tuple(p for p in PALM if p in names)


def check_target(text: str):
    """The target as a term, or a DexgroupError: a product of subgroups over the palm's x, y, z."""
    from ..algebra.terms import Cross, Dir, LineDir, Pt, args_of, has_meet
    from ..errors import DexgroupError

    t = work.target_term(text)
    bad = [str(a) for a in args_of(t) if isinstance(a, (Pt, LineDir)) or (isinstance(a, Dir) and a.name not in PALM)
           or (isinstance(a, Cross) and not {a.u, a.v} <= set(PALM))]
    if bad or has_meet(t):
        raise DexgroupError(
            f"a design target is a product of subgroups over the palm's directions x, y, z; '{text}' names "
            + (f"{', '.join(bad)}, which no design has before it is designed" if bad else "an intersection"),
            path="<target>", label="bad-target")
    return t


class Search:
    def __init__(self, problem: Problem, executor: Executor | None = None, progress=None, describe=None):
        self.p = problem
        self.describe = describe
        self.ex = executor or Executor()
        self.progress = progress or (lambda stage, done, total: None)
        self.stats = Stats()
        self.d = work.target_algebra(problem.target).shape[0]

    # -- stage 1 ------------------------------------------------------------------------
    def _survey(self) -> None:
        self.fingers = list(self.p.vocabulary.fingers())
        texts = [f.text for f in self.fingers]
        chunks = [texts[i : i + FINGER_TASK] for i in range(0, len(texts), FINGER_TASK)]
        facts: list = [None] * len(chunks)
        self.progress("fingers", 0, len(texts))
        done = 0
        for i, out in self.ex.as_completed(work.survey_fingers, [(c, self.p.target) for c in chunks]):
            facts[i] = out
            done += len(chunks[i])
            self.progress("fingers", done, len(texts))
        self.buckets: dict[tuple, list[int]] = defaultdict(list)  # (joints, cost, codim, excluded) -> fingers
        self.all_counts: dict[tuple, int] = defaultdict(int)  # (joints, cost) -> fingers of the vocabulary
        for n, (f, fact) in enumerate(zip(self.fingers, (x for chunk in facts for x in chunk))):
            self.all_counts[(f.joint_count, f.contact_cost)] += 1
            if fact is not None:
                self.buckets[(f.joint_count, f.contact_cost, *fact)].append(n)
        self.stats.fingers = len(self.fingers)
        self.stats.fingers_pruned = len(self.fingers) - sum(map(len, self.buckets.values()))
        self.taken: dict[tuple, list[int]] = {}  # bucket -> the fingers a rule can take, once derived

    # -- stage 2 ------------------------------------------------------------------------
    def _levels(self) -> list[tuple[tuple[int, int], list[tuple]]]:
        """The cost levels (joints, contact cost), each with its bucket combinations, in order."""
        lo, hi = self.p.fingers
        keys = sorted(self.buckets)
        levels: dict[tuple[int, int], list[tuple]] = defaultdict(list)
        for n in range(lo, hi + 1):
            for combo in combinations_with_replacement(keys, n):
                if sum(k[2] for k in combo) < 6 - self.d:
                    continue  # the fingers' tangent spaces cannot meet in dim T
                if not self.p.uncontrollable and sum(k[3] for k in combo) < self.d:
                    continue  # locked, they cannot exclude all of T
                levels[(sum(k[0] for k in combo), sum(k[1] for k in combo))].append(combo)
        return sorted(levels.items())

    def _take(self, buckets) -> None:
        """Derive the finger sets of the buckets not derived yet; keep the fingers a rule can take."""
        todo = [b for b in dict.fromkeys(buckets) if b not in self.taken]
        members = [n for b in todo for n in self.buckets[b]]
        if not members:
            return
        texts = [self.fingers[n].text for n in members]
        chunks = [texts[i : i + FINGER_TASK] for i in range(0, len(texts), FINGER_TASK)]
        sets = [x for out in self.ex.map(work.finger_sets, [(c, self.p.target) for c in chunks]) for x in out]
        ok = {n for n, s in zip(members, sets) if s is not None}
        for b in todo:
            self.taken[b] = [n for n in self.buckets[b] if n in ok]
            self.stats.fingers_pruned += len(self.buckets[b]) - len(self.taken[b])

    def _totals(self) -> dict[tuple[int, int], int]:
        """How many designs of the vocabulary have each cost (joints, contact simplicity): multisets
        of its fingers, every finger counted, by a programme over the fingers' costs."""
        lo, hi = self.p.fingers
        ways: dict[tuple[int, int, int], int] = {(0, 0, 0): 1}  # (fingers, joints, cost) -> multisets
        for key, count in sorted(self.all_counts.items()):
            new = dict(ways)
            for (n, j, c), w in ways.items():
                for m in range(1, hi - n + 1):
                    k = (n + m, j + m * key[0], c + m * key[1])
                    new[k] = new.get(k, 0) + w * comb(count + m - 1, m)
            ways = new
        out: dict[tuple[int, int], int] = defaultdict(int)
        for (n, j, c), w in ways.items():
            if lo <= n <= hi:
                out[(j, c)] += w
        return out

    def _candidates(self):
        """Every candidate design in search order: (text, joints, contact cost)."""
        for (joints, cost), combos in self._levels():
            self._take(b for combo in combos for b in combo)
            for combo in combos:
                parts = [combinations_with_replacement(self.taken[k], m) for k, m in _counts(combo).items()]
                for choice in product(*parts):
                    fingers = [self.fingers[n] for group in choice for n in group]
                    yield DesignSpec.of(fingers).text, joints, cost

    # -- stages 3 and 4 -----------------------------------------------------------------
    def run(self) -> Result:
        start = time.perf_counter()
        result = Result(self.p, [], self.stats, where=self.ex.describe())
        found: list[Design] = []
        pending = None
        try:
            self._survey()
            stream = self._candidates()
            pending = next(stream, None)
            order = 0
            while True:
                batch: list[tuple[str, int, int]] = []
                while pending is not None and len(batch) < ROUND:
                    batch.append(pending)
                    pending = next(stream, None)
                if batch:
                    tasks = [([t for t, _, _ in batch[i : i + TASK]], self.p.target, not self.p.uncontrollable)
                             for i in range(0, len(batch), TASK)]
                    outcomes = [o for out in self.ex.map(work.evaluate, tasks) for o in out]
                    for (text, _, _), o in zip(batch, outcomes):
                        self.stats.candidates += 1
                        order += 1
                        if o[0] in ("first-order", "uncontrollable"):
                            continue
                        self.stats.derived += 1
                        if o[0] != "target":
                            continue
                        self.stats.matched += 1
                        k, scheme = o[1], tuple(o[2])
                        if (k is None and not self.p.uncontrollable) or (
                                k is not None and self.p.max_actuators is not None and k > self.p.max_actuators):
                            continue
                        found.append(Design(DesignSpec.parse(text), k, scheme, order))
                    self.progress("designs", self.stats.candidates, None)
                bound = None if pending is None else (pending[1], self.d, pending[2], order + 1)
                if self._settled(found, bound):
                    break
            result.exhausted = pending is None
        except KeyboardInterrupt:
            result.complete = False
        if hasattr(self, "all_counts") and (result.complete or pending is not None):
            # the designs up to the cost where the search stopped that were never derived
            stop = None if result.exhausted or pending is None else (pending[1], pending[2])
            levels = self._totals().items()
            self.stats.pruned = sum(n for level, n in levels if stop is None or level <= stop) - self.stats.derived
        found.sort(key=lambda x: x.key)
        limit = self.p.limit or len(found)
        result.designs = [x for x in found if x.certified][:limit]
        result.more = max(0, len(found) - len(result.designs) - self.stats.rejected)
        self.stats.seconds = time.perf_counter() - start
        return result

    def _settled(self, found: list[Design], bound: tuple | None) -> bool:
        """Certify the leading designs once nothing underived can rank before the limit's last;
        True when the limit's designs are certified (or everything is derived and certified)."""
        while True:
            found.sort(key=lambda x: x.cost)
            limit = self.p.limit or len(found)
            if bound is not None and (not self.p.limit or len(found) < limit or not found[limit - 1].cost < bound):
                return False
            head = [x for x in found[:limit] if not x.check]
            if not head:
                return True
            self.progress("certificates", 0, len(head))
            done = 0
            for i, check in self.ex.as_completed(work.certify, [(x.spec.text, self.p.target, x.scheme, self.describe)
                                                                   for x in head]):
                head[i].check = check
                done += 1
                self.progress("certificates", done, len(head))
            for x in head:
                if x.certified:
                    self.stats.certified += 1
                else:
                    self.stats.rejected += 1
                    found.remove(x)


def _counts(combo) -> dict:
    out: dict = {}
    for k in combo:
        out[k] = out.get(k, 0) + 1
    return out


def design(problem: Problem, executor: Executor | None = None, progress=None, describe=None) -> Result:
    """Search for the designs of `problem` (see the module's docstring). `progress(stage, done,
    total)` is called as the stages go; `describe(analysis)`, if given, is kept with each
    certified design (`Design.check["analysis"]`): the CLI's printer of its derivation."""
    target = check_target(problem.target)
    voc = problem.vocabulary
    if voc.palm != palm_directions(target):
        from dataclasses import replace

        problem = replace(problem, vocabulary=replace(voc, palm=palm_directions(target)))
    return Search(problem, executor, progress, describe).run()


__all__ = ["Design", "FingerSpec", "Problem", "Result", "Search", "Stats", "design"]
