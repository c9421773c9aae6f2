"""`dexgroup sweep SPEC`: every member of a family analysed, the results kept in SQLite.

A family is a `.hand` template with slots (`family`) or a folder of URDF and MJCF models with
import options and postures (`models`); both give their members as `.hand` texts.

The table `results` is keyed by each member's canonical hash (`hands.canonical_hash`): members
equal up to finger order and renaming are analysed once, and a rerun skips every hash already
in the table. `members` maps each choice of slot values to its hash (or to the reason it is
not a hand). Each result is committed as it arrives, so Ctrl-C keeps every finished one and the
next run goes on from there. Workers receive the members' `.hand` texts (`analyse`), in tasks
whose order and content do not depend on the number of workers: the table is the same whatever
runs it.

Per member: the object's set, its dimension and status, whether the certificate agrees, the
fewest actuators that control the object (`schemes --minimal`; none where no choice does), and
the most that the member's own `actuate` lines leave uncontrolled.
"""

from __future__ import annotations

import json
import sqlite3
import time
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

from .cluster import Executor
from .family import Family
from .models import ModelFamily

TASK = 1  # members per task: an analysis takes a second or so, enough to pay for a task
SCHEMA = """
create table if not exists results (
    hash text primary key, name text, hand text, "set" text, dim integer, status text, ok integer,
    certificate integer, actuators integer, uncontrolled integer, seconds real);
create table if not exists members (
    params text primary key, hash text, error text);
"""
COLUMNS = ("hash", "name", "hand", "set", "dim", "status", "ok", "certificate", "actuators", "uncontrolled",
           "seconds")


def analyse(text: str) -> dict:
    """One member's row (see the module's docstring), from its `.hand` text."""
    from ..actuation.schemes import minimal
    from ..analysis.pipeline import analyze
    from ..language.parser import parse_text
    from .hands import canonical_hash

    start = time.process_time()
    hand = parse_text(text, path="<member>")
    a = analyze(hand, suggest=False)
    fewest = minimal(hand)
    left = [x.dim for x in a.actuation]
    return {"hash": canonical_hash(hand), "name": hand.name, "hand": text, "set": str(a.result), "dim": a.dim,
            "status": a.status, "ok": int(a.ok),
            "certificate": a.certificate.finite_dim if a.certificate is not None else None,
            "actuators": fewest.size if fewest is not None and fewest.controlling else None,
            "uncontrolled": max(left) if left else None, "seconds": round(time.process_time() - start, 3)}


@dataclass
class SweepResult:
    family: Family | ModelFamily
    db: Path
    rows: list[dict] = field(default_factory=list)  # per member, in order: params, hash, error, the result
    members: int = 0
    distinct: int = 0  # distinct hands among the valid members
    analysed: int = 0  # analysed by this run
    skipped: int = 0  # found in the table
    invalid: int = 0  # members that are not valid hands
    seconds: float = 0.0
    complete: bool = True
    where: str = "in this process"

    def summary(self) -> dict[str, dict[str, dict]]:
        """Per slot and value: the object's sets among its members (how many each) and the
        fewest actuators (the least, and how many members no actuation controls)."""
        out: dict[str, dict[str, dict]] = {}
        for name in self.family.slots:
            per: dict[str, dict] = {}
            for value in self.family.slots[name]:
                rows = [r for r in self.rows if r["params"][name] == value and r.get("set") is not None]
                sets: dict[str, int] = defaultdict(int)
                for r in rows:
                    sets[r["set"]] += 1
                ks = [r["actuators"] for r in rows if r["actuators"] is not None]
                per[value] = {"members": len(rows), "sets": dict(sets), "fewest_actuators": min(ks) if ks else None,
                              "uncontrollable": sum(r["actuators"] is None for r in rows),
                              "invalid": sum(1 for r in self.rows if r["params"][name] == value and r["error"])}
            out[name] = per
        return out


def _open(db: Path) -> sqlite3.Connection:
    from ..errors import DexgroupError

    try:
        con = sqlite3.connect(db)
        con.executescript(SCHEMA)
        con.execute(f"select {', '.join(map(_q, COLUMNS))} from results limit 1")
    except sqlite3.DatabaseError as err:
        raise DexgroupError(f"{db} is not a sweep's table ({err}); give another --db", path=str(db),
                            label="bad-table") from None
    return con


def _q(column: str) -> str:
    return f'"{column}"'


def sweep(family: Family | ModelFamily, db: Path, executor: Executor | None = None, progress=None) -> SweepResult:
    """Analyse every member of `family` not yet in the table `db`, then read the table back."""
    from ..errors import DexgroupError
    from ..language.parser import parse_text
    from .hands import canonical_hash

    ex = executor or Executor()
    progress = progress or (lambda stage, done, total: None)
    start = time.perf_counter()
    result = SweepResult(family, db, where=ex.describe())
    con = _open(db)
    try:
        members = []
        for values, text in family.members():
            params = json.dumps(values, sort_keys=True, ensure_ascii=False)
            try:
                if isinstance(text, DexgroupError):  # a model that did not import
                    raise text
                key, error = canonical_hash(parse_text(text, path="<member>")), None
            except DexgroupError as err:
                key, error = None, err.message
            members.append((params, values, text, key, error))
            con.execute("insert or replace into members values (?, ?, ?)", (params, key, error))
        con.commit()
        done = {h for (h,) in con.execute("select hash from results")}
        todo = list({key: text for _, _, text, key, _ in members if key is not None and key not in done}.items())
        result.members = len(members)
        result.invalid = sum(1 for m in members if m[3] is None)
        result.distinct = len({m[3] for m in members if m[3] is not None})
        result.skipped = result.distinct - len(todo)
        progress("members", result.skipped, result.distinct)
        tasks = [(text,) for _, text in todo]
        try:
            for n, (_, row) in enumerate(ex.as_completed(analyse, tasks), 1):
                con.execute(f"insert or replace into results values ({', '.join('?' * len(COLUMNS))})",
                            tuple(row[c] for c in COLUMNS))
                con.commit()  # each result as it arrives: an interruption keeps it
                result.analysed += 1
                progress("members", result.skipped + n, result.distinct)
        except KeyboardInterrupt:
            result.complete = False
        rows = {r[0]: dict(zip(COLUMNS, r)) for r in con.execute(f"select {', '.join(map(_q, COLUMNS))} from results")}
        for _, values, _, key, error in members:
            row = rows.get(key, {}) if key is not None else {}
            result.rows.append({"params": values, "hash": key, "error": error,
                                **{c: row.get(c) for c in COLUMNS if c not in ("hash", "hand")}})
    finally:
        con.close()
    result.seconds = time.perf_counter() - start
    return result


def table(db: Path) -> list[tuple]:
    """The results table, sorted by hash, without the timings: what a rerun or another executor
    must reproduce."""
    con = _open(db)
    try:
        cols = [c for c in COLUMNS if c != "seconds"]
        return sorted(con.execute(f"select {', '.join(map(_q, cols))} from results"))
    finally:
        con.close()
