"""The 3-D drawing (engine/drawing.py, engine/render3d.py), `dexgroup draw` and `Analysis.draw()`.

Geometry is checked from the drawing's coordinates, never from pixels; the files are
checked for being what they claim (well-formed SVG with the names as text, a PNG with
the names in its metadata).
"""

from __future__ import annotations

import json
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest

import dexgroup
from dexgroup.algebra.terms import Dir
from dexgroup.api import analyze
from dexgroup.cli import main
from dexgroup.certificate.witness import make_witness
from dexgroup.render.drawing import drawing
from support import CATALOG, HANDS_DIR, catalog_hand

SVG = "{http://www.w3.org/2000/svg}"


def _distance_to_line(q, p, u) -> float:
    u = np.asarray(u) / np.linalg.norm(u)
    d = np.asarray(q) - np.asarray(p)
    return float(np.linalg.norm(d - np.dot(d, u) * u))


def _point_names(hand) -> set[str]:
    return {j.point for f in hand.fingers for j in f.joints if j.point} | {f.contact.name for f in hand.fingers}


def _first_actuation(hand):
    return [r.text for r in hand.actuations[0].axes] if hand.actuations else None


# In the quick loop, the hands whose joints draw differently (cylindrical and helical with its
# pitch, prismatic, universal, planar revolutes); the rest, each about a second of CPU, are slow.
QUICK_DRAWN = ("2F-1CR1HR.hand", "2F-2P-gripper.hand", "3F-2UR1RR.hand", "3F-3RR-planar.hand")


@pytest.mark.parametrize("name", [n if n in QUICK_DRAWN else pytest.param(n, marks=pytest.mark.slow) for n in CATALOG])
def test_draw_every_catalog_hand(tmp_path, name):
    """SVG and PNG files of every catalog hand: well formed, carrying the names of its points."""
    hand = catalog_hand(name)
    d = drawing(hand, actuate=_first_actuation(hand))
    d.save(str(tmp_path / "h.svg"))
    d.save(str(tmp_path / "h.png"))
    root = ElementTree.parse(tmp_path / "h.svg").getroot()
    assert root.tag == SVG + "svg"
    words = {(t.text or "").strip().split(" ")[0] for t in root.iter(SVG + "text")}  # "A2 (pitch 0.004)" names A2
    assert _point_names(hand) <= words
    from PIL import Image

    with Image.open(tmp_path / "h.png") as png:
        assert png.format == "PNG" and png.size[0] > 300
        described = png.text["Description"]
    assert all(n in described for n in _point_names(hand))


@pytest.mark.parametrize("name", CATALOG)
def test_drawn_motions_are_the_objects(name):
    """Every free (and uncontrolled) motion drawn from the derivation's result is a twist of
    the object at the grasp by the numeric certificate; where no rule reduces the set, the
    certificate's own twists are drawn, as many as the set's dimension at the grasp."""
    hand = catalog_hand(name)
    a = analyze(hand)
    d = drawing(hand, actuate=_first_actuation(hand), analysis=a)
    free = d.find("motion", role="free")
    if a.status == "proved":
        assert free and all(e.checked is True for e in free)
    else:
        assert all(e.checked is None for e in free)
        from dexgroup.certificate import lie
        from dexgroup.certificate.certify import closed_chain

        cc = closed_chain(hand, d.witness)  # at the geometry drawn
        drawn = np.array([_twist(e) for e in free]).T
        assert lie.same_space(drawn, cc.object_tangent(np.zeros(sum(cc.sizes))))
    assert all(e.checked is not False for e in d.find("motion"))


def _twist(e) -> np.ndarray:
    """The twist a drawn motion stands for, from its coordinates."""
    from dexgroup.certificate import lie

    if e.motion == "translation":
        return lie.translation_twist(e.direction)
    return lie.screw_twist(e.point(), e.direction, e.pitch or 0.0)


def test_2F_2RR_escaping_axis_through_C1_and_C2():
    """With every joint actuated, what escapes is the rotation about the line C1C2: the red
    axis passes through both contact points (coordinates), and is the certificate's."""
    hand = catalog_hand("2F-2RR")
    d = drawing(hand, actuate=["A1", "B1", "A2", "B2"])
    (axis,) = d.find("motion", role="uncontrolled")
    assert axis.motion == "rotation" and axis.checked is True and axis.pitch is None
    anchor, a, b = (np.array(p) for p in axis.points)
    for c in ("C1", "C2"):
        q = d.find("contact", c)[0].point()
        assert _distance_to_line(q, anchor, axis.direction) < 1e-9
        t = np.dot(q - a, b - a) / np.dot(b - a, b - a)
        assert 0 < t < 1  # the drawn segment reaches past both points
    # the free motions: G(y) is two translations normal to y and a rotation about a parallel to y
    g = d.find("motion", "{G(y)}", role="free")
    assert sorted(e.motion for e in g) == ["rotation", "translation", "translation"]
    y = np.array([0.0, 1.0, 0.0])
    for e in g:
        assert abs(abs(np.dot(e.direction, y)) - (1.0 if e.motion == "rotation" else 0.0)) < 1e-9


def test_joint_axes_from_the_witness():
    """Revolute axes pass through their points along their witness directions; a universal
    joint is its point and two perpendicular axes through it; a prismatic joint an arrow."""
    hand = catalog_hand("3F-2UR1RR")
    d = drawing(hand)
    w = d.witness
    for f in hand.fingers:
        for j in f.joints:
            for axis in j.axes():
                (e,) = d.find("joint", axis.name)
                assert e.motion == "rotation"
                p = w.point(j.point)
                assert all(_distance_to_line(q, p, e.direction) < 1e-9 for q in e.points)
                assert abs(abs(np.dot(e.direction, w.direction(Dir(str(axis.direction))))) - 1) < 1e-9
    z, u1 = d.find("joint", "A1:z")[0], d.find("joint", "A1:u1")[0]
    assert abs(np.dot(z.direction, u1.direction)) < 1e-9
    assert d.find("joint", "A1")[0].motion == "universal"
    gripper = drawing(catalog_hand("2F-2P-gripper"))
    arrows = [e for e in gripper.find("joint") if e.motion == "translation"]
    assert arrows and all(abs(abs(e.direction[0]) - 1) < 1e-9 for e in arrows)  # prismatic along x


def test_draw_at_a_configuration():
    """Turning A1 moves the hand; the object is rigid (point contacts with friction keep the
    contact points on the object, so their distance stays), the rest of the chain follows,
    and the escaping axis still passes through the moved contact points."""
    hand = catalog_hand("2F-2RR")
    at_grasp = drawing(hand)
    moved = drawing(hand, actuate=["A1", "B1", "A2", "B2"], at={"A1": 0.1})
    c = {k: (at_grasp.find("contact", k)[0].point(), moved.find("contact", k)[0].point()) for k in ("C1", "C2")}
    assert np.linalg.norm(c["C1"][0] - c["C1"][1]) > 1e-3
    assert abs(np.linalg.norm(c["C1"][0] - c["C2"][0]) - np.linalg.norm(c["C1"][1] - c["C2"][1])) < 1e-9
    (axis,) = moved.find("motion", role="uncontrolled")
    assert axis.checked is True
    assert all(_distance_to_line(c[k][1], axis.points[0], axis.direction) < 1e-9 for k in ("C1", "C2"))
    assert all(e.checked is True for e in moved.find("motion", role="free"))
    # the finger's joint B1 turned with A1 about the palm's y: still on a parallel to y
    (b1,) = moved.find("joint", "B1:v1")
    assert abs(abs(b1.direction[1]) - 1) < 1e-9


def _draw(capsys, *args):
    main(["draw", *args])
    return capsys.readouterr()


def test_draw_cli(capsys, tmp_path):
    out = _draw(capsys, str(HANDS_DIR / "2F-2RR.hand"), "--actuate", "A1,B1,A2,B2", "-o", str(tmp_path / "d.pdf"),
                "--format", "json")
    data = json.loads(out.out)
    assert (tmp_path / "d.pdf").read_bytes()[:5] == b"%PDF-"
    assert data["uncontrolled"] == "{R(C1, line(C1,C2))}"
    kinds = {e["kind"] for e in data["elements"]}
    assert {"frame", "joint", "link", "contact", "normal", "motion", "object"} <= kinds
    text = _draw(capsys, str(HANDS_DIR / "2F-2RR.hand"), "-o", str(tmp_path / "d.svg")).out
    assert "free motions of the object: {G(y)}·{R(C1, line(C1,C2))} (dim 4, proved)" in text


@pytest.mark.parametrize("args, label", [
    (["-o", "d.gif"], "bad-output"),
    (["-o", "d.svg", "--at", "Q7=0.1"], "unknown-axis"),
])
def test_draw_cli_errors(capsys, tmp_path, args, label):
    args = [str(tmp_path / a) if a.startswith("d.") else a for a in args]
    with pytest.raises(SystemExit) as e:
        main(["draw", str(HANDS_DIR / "2F-2RR.hand"), *args, "--format", "json"])
    assert e.value.code == 2
    assert json.loads(capsys.readouterr().out)["error"] == label
    assert not any(tmp_path.iterdir())


def test_analysis_draw_in_jupyter():
    """`a.draw()` is shown inline: an SVG with the hand's names; `.figure()` is matplotlib's."""
    a = dexgroup.analyze(catalog_hand("2F-2RR"), actuate=["A1", "B1", "A2", "B2"])
    d = a.draw()
    assert d.uncontrolled == str(a.result)
    svg = d._repr_svg_()
    root = ElementTree.fromstring(svg)
    assert {"C1", "C2", "A1", "B2"} <= {(t.text or "").strip() for t in root.iter(SVG + "text")}
    from matplotlib.figure import Figure

    fig = d.figure()
    assert isinstance(fig, Figure)
    # Jupyter shows the figure as its picture, not as `<Figure size 800x700 with 1 Axes>`
    inline = ElementTree.fromstring(fig._repr_svg_())
    assert {"C1", "C2"} <= {(t.text or "").strip() for t in inline.iter(SVG + "text")}
    assert fig._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"


def test_draw_an_imported_model_at_its_real_geometry(capsys, tmp_path):
    """A URDF is imported and drawn at its real joints: the contact points are the model's
    (the importer's geometry), and a coupled hand's outer bound is drawn by the certificate's
    twists, as many as the coupled set's dimension."""
    from dexgroup.api import analyze
    from dexgroup.models.importer import Options, import_model

    model = Path(__file__).parent / "models" / "mimic_2f.urdf"
    out = _draw(capsys, str(model), "-o", str(tmp_path / "m.svg"), "--format", "json").out
    data = json.loads(out)
    assert data["geometry"].startswith("real geometry of ")
    imp = import_model(model, Options())
    contacts = {e["name"]: np.array(e["points"][0]) for e in data["elements"] if e["kind"] == "contact"}
    assert contacts and all(np.allclose(p, imp.witness.point(n), atol=1e-6) for n, p in contacts.items())
    a = analyze(imp.hand)
    free = [e for e in data["elements"] if e["kind"] == "motion" and e["role"] == "free"]
    assert a.derivation.relation == "⊆" and " ⊆ " in data["notes"][0]
    assert len(free) == a.certificate.tangent_dim < a.dim  # the coupled set's twists at the grasp, not the bound


def _text_boxes(fig):
    renderer = fig.canvas.get_renderer()
    return [(t.get_text(), t.get_window_extent(renderer)) for t in fig.texts if t.get_text().strip()]


@pytest.mark.slow
def test_the_real_shadow_hands_labels_do_not_overlap():
    """At the scale of a real hand (the Shadow hand's URDF: five fingers, 24 joints), every text
    of the picture, the labels, title and caption alike, keeps clear of every other: measured
    as the text boxes matplotlib lays out, at the resolution the file is written."""
    from dexgroup.models.importer import Options, import_model

    imp = import_model(Path(__file__).parent / "models" / "real" / "shadow_hand_right.urdf", Options())
    d = drawing(imp.hand, geometry=imp.witness)
    fig = d.figure()
    fig.set_dpi(110)
    fig.canvas.draw()
    boxes = _text_boxes(fig)
    names = [t for t, _ in boxes]
    contacts = [f.contact.name for f in imp.hand.fingers]
    assert set(contacts) <= set(names)  # the contacts first, all of them
    joints = {j.label for f in imp.hand.fingers for j in f.joints}
    shown = joints & set(names)
    listed = next((t for t in names if t.startswith("not labelled")), "")
    assert shown | {j for j in joints if j in listed} == joints  # a joint is labelled, or listed at the foot
    assert len(shown) >= len(joints) // 2
    assert not any(":" in t for t in shown)  # by the joint's name, not its axes' (FFJ4:u_FFJ4)
    clashes = [(a, b) for i, (a, p) in enumerate(boxes) for b, q in boxes[i + 1:] if p.overlaps(q)]
    assert clashes == []
    W, H = fig.bbox.width, fig.bbox.height
    assert all(0 <= p.x0 and p.x1 <= W and 0 <= p.y0 and p.y1 <= H for _, p in boxes)


@pytest.mark.parametrize("name", CATALOG)
def test_a_drawn_hand_looks_like_a_hand(name):
    """Where the relations leave the geometry free, the drawing's witness is drawn about the
    places of a hand: the fingers stand on one side of the palm (their contacts above it, each
    finger's contact above its first joint) and reach in towards the object, rather than
    anywhere, through each other and the palm, as the certificate's random witness does."""
    hand = catalog_hand(name)
    d = drawing(hand)
    w = d.witness
    assert w is make_witness(hand, 0, layout="hand")
    for f in hand.fingers:
        c = w.point(f.contact.name)
        assert c[2] > 0.5
        first = next((j.point for j in f.joints if j.point is not None), None)
        if first is not None:
            assert c[2] > w.point(first)[2]
    assert d.find("motion") and all(e.checked is not False for e in d.find("motion"))  # still generic: checked
