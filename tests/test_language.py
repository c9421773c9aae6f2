"""The .hand language: what parses, into which models, with which source spans."""

from __future__ import annotations

import gc
import pickle
import weakref

import pytest

import dexgroup
from dexgroup.hand.model import DirectionName, Line
from dexgroup.language.validate import geometry, resolve_axis
from support import CATALOG, HANDS_DIR, PAPER_HANDS, catalog_hand, marked


def outline(hand: dexgroup.Hand) -> list[str]:
    """One line a finger: `name: kind point dirs, … | contact type`."""
    out = []
    for f in hand.fingers:
        joints = ", ".join(
            " ".join([j.kind, j.point or "-", *map(str, j.directions)]) for j in f.joints
        )
        out.append(f"{f.name}: {joints} | {f.contact.name} {f.contact.type}")
    return out


@pytest.mark.parametrize("name", CATALOG)
def test_every_catalog_hand_parses(name):
    text = (HANDS_DIR / name).read_text(encoding="utf-8")
    hand = catalog_hand(name)
    assert text.startswith("#"), "each catalog hand starts with a comment saying what hand it is"
    assert hand.name == name.removesuffix(".hand")
    assert hand.fingers and all(f.contact.name for f in hand.fingers)


# Read off the three files of issue 2 (the paper's figures 3, 4 and 5).
PAPER = {
    "2F-2RR.hand": (
        [
            "1: revolute A1 u1, revolute B1 v1 | C1 point-with-friction",
            "2: revolute A2 u2, revolute B2 v2 | C2 point-with-friction",
        ],
        ["parallel u1 v1 u2 v2 y"],
        [(None, ("A1", "B1", "A2", "B2"))],
    ),
    "3F-2UR1RR.hand": (
        [
            "1: universal A1 z u1, revolute B1 v1 | C1 point-with-friction",
            "2: universal A2 z u2, revolute B2 v2 | C2 point-with-friction",
            "3: revolute A3 u3, revolute B3 v3 | C3 point-with-friction",
        ],
        ["perpendicular u1 z", "perpendicular u2 z", "parallel u1 v1", "parallel u2 v2", "parallel u3 v3 x"],
        [],
    ),
    "4F-4RRR.hand": (
        [f"{i}: revolute A{i} u{i}, revolute B{i} v{i}, revolute D{i} w{i} | C{i} soft-finger" for i in range(1, 5)],
        ["parallel u1 v1 w1 u3 v3 w3", "parallel u2 v2 w2 u4 v4 w4", "perpendicular u1 u2",
         "perpendicular u1 z", "perpendicular u2 z"],
        [],
    ),
}


@pytest.mark.parametrize("name", PAPER_HANDS)
def test_paper_hands_models(name):
    fingers, relations, actuations = PAPER[name]
    hand = catalog_hand(name)
    assert outline(hand) == fingers
    assert [str(r) for r in hand.relations] == relations
    assert [(a.name, tuple(r.text for r in a.axes)) for a in hand.actuations] == actuations


# -- spans ---------------------------------------------------------------------------
# `«` marks where the model starts; `covers` is the text its span must cover.
SPANNED = """\
hand "spans" {
    «finger thumb {
        revolute A1 along u1
        universal A2 along z, u2
        contact C1 soft-finger
    }
    finger 2 { revolute B1 along v1  contact C2 point-with-friction normal n }
    parallel u1 v1 y
    perpendicular line(C1, C2) z
    actuate proximal: A1 A2:z
}"""


def _mark(needle: str, nth: int = 0) -> str:
    """SPANNED with `«` before the nth occurrence of needle."""
    at = -1
    for _ in range(nth + 1):
        at = SPANNED.replace("«", "").index(needle, at + 1)
    plain = SPANNED.replace("«", "")
    return plain[:at] + "«" + plain[at:]


@pytest.mark.parametrize(
    "needle, nth, select",
    [
        pytest.param("revolute A1 along u1", 0, lambda h: h.fingers[0].joints[0].span, id="joint"),
        pytest.param("universal A2 along z, u2", 0, lambda h: h.fingers[0].joints[1].span, id="universal-joint"),
        pytest.param("A2", 0, lambda h: h.fingers[0].joints[1].point_span, id="joint-point"),
        pytest.param("u2", 0, lambda h: h.fingers[0].joints[1].directions[1].span, id="joint-direction"),
        pytest.param("contact C1 soft-finger", 0, lambda h: h.fingers[0].contact.span, id="contact"),
        pytest.param("C2", 0, lambda h: h.fingers[1].contact.name_span, id="contact-point"),
        pytest.param("point-with-friction", 0, lambda h: h.fingers[1].contact.type_span, id="contact-type"),
        pytest.param("contact C2 point-with-friction normal n", 0, lambda h: h.fingers[1].contact.span,
                     id="contact-with-normal"),
        pytest.param("thumb", 0, lambda h: h.fingers[0].name_span, id="finger-name"),
        pytest.param("parallel u1 v1 y", 0, lambda h: h.relations[0].span, id="relation"),
        pytest.param("v1", 1, lambda h: h.relations[0].terms[1].span, id="relation-term"),
        pytest.param("perpendicular line(C1, C2) z", 0, lambda h: h.relations[1].span, id="relation-with-line"),
        pytest.param("line(C1, C2)", 0, lambda h: h.relations[1].terms[0].span, id="line-term"),
        pytest.param("actuate proximal: A1 A2:z", 0, lambda h: h.actuations[0].span, id="actuation"),
        pytest.param("A2:z", 0, lambda h: h.actuations[0].axes[1].span, id="axis"),
    ],
)
def test_spans(needle, nth, select):
    text, (line, column), _ = marked(_mark(needle, nth))
    span = select(dexgroup.parse_text(text))
    assert (span.line, span.column) == (line, column)
    assert span.end_line == line
    assert text.split("\n")[line - 1][column - 1 : span.end_column - 1] == needle


def test_multiline_spans_start_at_the_keyword():
    text, (line, column), _ = marked(SPANNED)
    finger = dexgroup.parse_text(text).fingers[0]
    assert (finger.span.line, finger.span.column) == (line, column)
    assert finger.span.end_line == line + 4  # the finger's closing brace, four lines down


def test_spans_in_a_catalog_file():
    """Positions in 2F-2RR.hand, found by searching its text (not typed in)."""
    text = (HANDS_DIR / "2F-2RR.hand").read_text(encoding="utf-8")
    lines = text.split("\n")

    def where(needle):
        for n, line in enumerate(lines, 1):
            if needle in line:
                return n, line.index(needle) + 1
        raise AssertionError(needle)

    hand = catalog_hand("2F-2RR")
    b2, c2 = hand.finger("2").joints[1], hand.finger("2").contact
    assert (b2.span.line, b2.span.column) == where("revolute B2 along v2")
    assert (c2.span.line, c2.span.column) == where("contact C2 point-with-friction")
    assert (hand.relations[0].span.line, hand.relations[0].span.column) == where("parallel u1 v1 u2 v2 y")
    assert (hand.actuations[0].span.line, hand.actuations[0].span.column) == where("actuate A1 B1")


# -- actuation -------------------------------------------------------------------------
ACTUATED = """hand "act" {
    finger 1 { universal A1 along z, u1  revolute B1 along v1  contact C1 pcwf }
    finger 2 { revolute A3 along u3  cylindrical P3 along w  helical H3 along w pitch 0.01  contact C3 pcwf }
    finger 3 { prismatic along x  contact C4 pcwf }
    %s
}"""


@pytest.mark.parametrize(
    "line, name, refs, axes",
    [
        pytest.param("actuate B1 A3", None, ["B1", "A3"], ["B1:v1", "A3:u3"], id="points"),
        pytest.param("actuate proximal: B1 A3", "proximal", ["B1", "A3"], ["B1:v1", "A3:u3"], id="named"),
        pytest.param("actuate proximal : B1", "proximal", ["B1"], ["B1:v1"], id="named-spaced-colon"),
        # A universal joint has two axes, so each is named POINT:DIRECTION.
        pytest.param("actuate A1:z A1:u1", None, ["A1:z", "A1:u1"], ["A1:z", "A1:u1"], id="qualified"),
        pytest.param("actuate s: A3:u3", "s", ["A3:u3"], ["A3:u3"], id="named-qualified"),
        # A cylindrical joint turns about and slides along w: `P3:w` and `P3:w:slide`.
        pytest.param("actuate P3:w:slide H3", None, ["P3:w:slide", "H3"], ["P3:w:slide", "H3:w"], id="slide-helical"),
        # A prismatic joint without a point: its axis is just its direction.
        pytest.param("actuate x", None, ["x"], ["x"], id="pointless-prismatic"),
    ],
)
def test_actuation(line, name, refs, axes):
    hand = dexgroup.parse_text(ACTUATED % line)
    (act,) = hand.actuations
    assert act.name == name
    assert [r.text for r in act.axes] == refs
    assert [resolve_axis(hand, r)[0].name for r in act.axes] == axes


def test_several_schemes_in_order():
    hand = dexgroup.parse_text(ACTUATED % "actuate B1\n    actuate distal: A3 B1\n    actuate A1:u1")
    assert [(a.name, len(a.axes)) for a in hand.actuations] == [(None, 1), ("distal", 2), (None, 1)]


@pytest.mark.parametrize(
    "point, motions",
    [
        # joints.toml: a revolute joint turns (R), a cylindrical one turns and slides (R, T),
        # a helical one screws (H), a universal one turns about two axes (R, R).
        pytest.param("B1", ["R"], id="revolute"),
        pytest.param("P3", ["R", "T"], id="cylindrical"),
        pytest.param("H3", ["H"], id="helical"),
        pytest.param("A1", ["R", "R"], id="universal"),
    ],
)
def test_axis_motions(point, motions):
    hand = dexgroup.parse_text(ACTUATED % "")
    assert [a.motion for a in hand.axes() if a.point == point] == motions


# -- joints, contacts, fingers ---------------------------------------------------------------
ONE = 'hand "one" { finger 1 { %s  contact C1 point-with-friction } }'


@pytest.mark.parametrize(
    "joint, kind, point, directions, pitch, dof",
    [
        pytest.param("revolute A along u", "revolute", "A", ["u"], None, 1, id="revolute"),
        pytest.param("prismatic P along u", "prismatic", "P", ["u"], None, 1, id="prismatic"),
        pytest.param("prismatic along u", "prismatic", None, ["u"], None, 1, id="prismatic-no-point"),
        pytest.param("helical H along u pitch 0.5", "helical", "H", ["u"], 0.5, 1, id="helical"),
        pytest.param("helical H along u pitch -2", "helical", "H", ["u"], -2.0, 1, id="helical-negative"),
        pytest.param("helical H along u pitch p", "helical", "H", ["u"], "p", 1, id="helical-symbolic"),
        pytest.param("cylindrical K along u", "cylindrical", "K", ["u"], None, 2, id="cylindrical"),
        pytest.param("universal U along u, v", "universal", "U", ["u", "v"], None, 2, id="universal"),
        pytest.param("spherical S", "spherical", "S", [], None, 3, id="spherical"),
    ],
)
def test_joint_kinds(joint, kind, point, directions, pitch, dof):
    (j,) = dexgroup.parse_text(ONE % joint).fingers[0].joints
    assert (j.kind, j.point, [str(d) for d in j.directions], j.pitch, j.dof) == (kind, point, directions, pitch, dof)


@pytest.mark.parametrize(
    "contact, type_, normal, along",
    [
        pytest.param("contact C1 point-with-friction", "point-with-friction", None, None, id="pwf"),
        # Aliases from contacts.toml become the catalog's own name.
        pytest.param("contact C1 hard-finger", "point-with-friction", None, None, id="alias-hard-finger"),
        pytest.param("contact C1 sf", "soft-finger", None, None, id="alias-sf"),
        pytest.param("contact C1 pc normal n", "point-without-friction", "n", None, id="normal"),
        pytest.param("contact C1 line-without-friction normal n along w", "line-without-friction", "n", "w",
                     id="normal-and-along"),
        pytest.param("contact C1 line-with-friction along w", "line-with-friction", None, "w", id="along"),
    ],
)
def test_contacts(contact, type_, normal, along):
    c = dexgroup.parse_text(f'hand "c" {{ finger 1 {{ revolute A1 along u  {contact} }} }}').fingers[0].contact
    assert (c.type, c.normal and c.normal.name, c.along and c.along.name) == (type_, normal, along)


def test_a_contact_line_lies_in_the_tangent_plane():
    hand = dexgroup.parse_text('hand "c" { finger 1 { revolute A1 along u  contact C1 line-without-friction normal n along w } }')
    assert geometry(hand).perpendicular(DirectionName(name="w"), DirectionName(name="n"))


@pytest.mark.parametrize(
    "names",
    [
        pytest.param(["1", "2"], id="numbers"),
        pytest.param(["thumb", "index"], id="identifiers"),
        pytest.param(["1", "thumb", "_spare2", "10"], id="mixed"),
    ],
)
def test_finger_names(names):
    body = " ".join(
        f"finger {n} {{ revolute A{i} along u{i}  contact C{i} pcwf }}" for i, n in enumerate(names)
    )
    hand = dexgroup.parse_text(f'hand "names" {{ {body} }}')
    assert [f.name for f in hand.fingers] == names
    assert hand.finger(names[-1]).contact.name == f"C{len(names) - 1}"


# -- comments, whitespace ---------------------------------------------------------------------
COMPACT = 'hand "w" { finger 1 { revolute A1 along u1 contact C1 pcwf } parallel u1 y actuate s: A1 }'
SPREAD = [
    # every token on its own line, with comments and blank lines between
    'hand\n"w"\n{\n# a comment\nfinger\n1\n{\nrevolute\nA1\nalong\nu1\n\n\ncontact C1 pcwf # tip\n}\n'
    "parallel   u1\ty\n  actuate s :A1\n}\n# the end, no newline after",
    # tabs, CRLF line ends, form feeds
    'hand "w" {\r\n\tfinger 1 {\r\n\t\trevolute A1 along u1\r\n\t\tcontact C1 pcwf\r\n\t}\r\n\f parallel u1 y\r\n\tactuate s: A1\r\n}\r\n',
    # comments that look like statements
    '# hand "other" { }\nhand "w" { # finger 2 { }\n finger 1 { revolute A1 along u1 contact C1 pcwf } # parallel u1 z\n'
    " parallel u1 y actuate s: A1 }",
]


def _without_spans(data):
    if isinstance(data, dict):
        return {k: _without_spans(v) for k, v in data.items() if not k.endswith("span")}
    if isinstance(data, (list, tuple)):
        return [_without_spans(v) for v in data]
    return data


@pytest.mark.parametrize("text", [pytest.param(t, id=f"layout-{i}") for i, t in enumerate(SPREAD)])
def test_comments_and_whitespace_do_not_change_the_model(text):
    expected = _without_spans(dexgroup.parse_text(COMPACT).model_dump())
    assert _without_spans(dexgroup.parse_text(text).model_dump()) == expected


# -- line(P, Q) ---------------------------------------------------------------------------------
LINES = """hand "lines" {
    finger 1 { revolute A1 along u1  contact C1 pcwf }
    finger 2 { revolute A2 along u2  contact C2 pcwf }
    finger 3 { revolute A3 along u3  contact C3 pcwf }
    %s
}"""


@pytest.mark.parametrize(
    "relation, terms",
    [
        pytest.param("parallel line(C1, C3) u2", [("line", "C1", "C3"), ("name", "u2")], id="line-first"),
        pytest.param("parallel u2 line(C3,C1)", [("name", "u2"), ("line", "C3", "C1")], id="no-spaces"),
        pytest.param("perpendicular line(C1, C2) line(A1, A2) z",
                     [("line", "C1", "C2"), ("line", "A1", "A2"), ("name", "z")], id="two-lines"),
    ],
)
def test_line_in_relations(relation, terms):
    (r,) = dexgroup.parse_text(LINES % relation).relations
    got = [(t.kind, t.p, t.q) if isinstance(t, Line) else (t.kind, t.name) for t in r.terms]
    assert got == terms


def test_line_is_one_direction_either_way():
    # line(C1, C3) and line(C3, C1) span one line: parallel to u2 is the same fact.
    hand = dexgroup.parse_text(LINES % "parallel line(C3, C1) u2")
    assert geometry(hand).parallel(Line(p="C1", q="C3"), DirectionName(name="u2"))
    assert str(hand.relations[0].terms[0]) == "line(C3, C1)"


@pytest.mark.parametrize("enabled", [True, False])
@pytest.mark.parametrize("text", [(HANDS_DIR / "2F-2RR.hand").read_text(), 'hand "x" { finger 1 { revolute A1 along } }'])
def test_reading_leaves_the_garbage_collector_as_it_was(enabled, text):
    # The collector is paused while a text is read (engine/parser.py), and must come back as
    # it was, after a hand and after a syntax error alike.
    import gc

    was = gc.isenabled()
    (gc.enable if enabled else gc.disable)()
    try:
        try:
            dexgroup.loads(text)
        except dexgroup.DexgroupError:
            pass
        assert gc.isenabled() is enabled
    finally:
        (gc.enable if was else gc.disable)()


def test_a_hands_knowledge_base_lives_as_long_as_the_hand_not_the_process():
    hand = dexgroup.load(HANDS_DIR / "3F-2UR1RR.hand")
    g = geometry(hand)
    assert geometry(hand) is g  # made once per hand
    assert pickle.loads(pickle.dumps(hand)) == hand  # not pickled with it: made again from the fields
    dexgroup.api.summary_text(hand)  # what `check` does with it
    gone = weakref.ref(hand)
    del hand, g
    gc.collect()
    assert gone() is None, "a module-level cache still holds the hand"
