"""The checks of a hand's named bodies and the joints between them (validate.py runs them, with
its checker: `check.fail`, `check.unit`, `check.once`, `check.stop`)."""

from __future__ import annotations

from ..errors import Span, did_you_mean
from ..hand.model import Body, Hand, RawBodies

PALM_BODY, OBJECT_BODY = "palm", "object"


def declared_bodies(check, lines: list[RawBodies]) -> tuple[Body, ...]:
    """The `body` lines' names, each declared once; `palm` and `object` are there always."""
    seen: dict[str, Body] = {}
    for line in lines:
        for name, span in line.names:
            with check.unit():
                if name in (PALM_BODY, OBJECT_BODY):
                    raise check.fail("reserved-body", f"'{name}' is always a body of the hand; declare only its links",
                                     span)
                check.once(seen, name, Body(name=name, span=span), "duplicate-body", f"body {name} is declared twice",
                           span, f"body {name} is first declared here", lambda b: b.span)
    return tuple(seen.values())


def check_graph(check, hand: Hand) -> None:
    """Every body a joint names is declared (or the palm); the object is reached by contacts only;
    every declared body is joined by two joints at least and, through them, to the palm."""
    known = {b.name: b for b in hand.bodies}
    names = [PALM_BODY, *known]

    def body(name: str, span: Span, what: str) -> None:
        if name == OBJECT_BODY:
            raise check.fail("object-body", f"{what} the object: only a finger's contact touches the object", span)
        if name != PALM_BODY and name not in known:
            raise check.fail("unknown-body", f"{what} '{name}', which is no body of the hand{did_you_mean(name, names)}"
                             " (declare it with `body " + name + "`; the palm is `palm`)", span)

    ends: list[tuple[str, str]] = []  # the edges the named bodies have, by their ends
    for f in hand.fingers:
        previous = f.base
        with check.unit():
            body(f.base, f.base_span, f"finger {f.name} starts from")
        for k, j in enumerate(f.joints, 1):
            target = j.target or f"{f.name}.{k}"
            if j.target is not None:
                with check.unit():
                    body(j.target, j.target_span, f"joint {j.label} leads to")
            ends.append((previous, target))
            previous = target
        ends.append((previous, OBJECT_BODY))
    for j in hand.joints:
        with check.unit():
            body(j.source, j.source_span, f"joint {j.label} comes from")  # type: ignore[arg-type]
            body(j.target, j.target_span, f"joint {j.label} leads to")  # type: ignore[arg-type]
            if j.source == j.target:
                raise check.fail("self-joint", f"joint {j.label} joins body {j.source} to itself", j.target_span)
            ends.append((j.source, j.target))  # type: ignore[arg-type]
    check.stop()
    degree: dict[str, int] = {}
    neighbours: dict[str, set[str]] = {}
    for a, b in ends:
        for x, y in ((a, b), (b, a)):
            degree[x] = degree.get(x, 0) + 1
            neighbours.setdefault(x, set()).add(y)
    reached, todo = {PALM_BODY}, [PALM_BODY]
    while todo:
        for y in neighbours.get(todo.pop(), ()):
            if y not in reached:
                reached.add(y)
                todo.append(y)
    for declared in hand.bodies:
        with check.unit():
            n = degree.get(declared.name, 0)
            if n < 2:
                raise check.fail("dead-end-body", f"body {declared.name} is joined by "
                                 f"{'no joint' if not n else 'one joint only'}: a link carries the object only between"
                                 " two joints at least", declared.span)
            if declared.name not in reached:
                raise check.fail("floating-body", f"body {declared.name} is not joined to the palm by any chain of"
                                 " joints", declared.span)
