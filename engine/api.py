"""The public Python API: load a hand, and ask what it can do.

    >>> import dexgroup
    >>> hand = dexgroup.load("2F-2RR")          # a catalog hand by name, or a path
    >>> dexgroup.mobility(hand).M
    4

Errors are `DexgroupError`s that name the argument at fault (`<claim>`, `<actuate>`),
not a command-line option.
"""

from __future__ import annotations

from pathlib import Path

from .derivation.hand_terms import contact_equivalent, joint_subgroup
from .hand.mobility import Mobility, mobility
from .hand.model import Hand
from .language import parser
from .language.parser import parse_text

__all__ = ["load", "loads", "parse_text", "catalog", "mobility", "Mobility", "verify", "summary_text", "summary_json"]


def catalog() -> dict[str, Path]:
    """The catalog's hands, by name (a file's name without `.hand`), in name order."""
    from .resources import data_dir

    return {p.stem: p for p in sorted(data_dir("catalogs").joinpath("hands").glob("*.hand"))}


def load(source: str | Path) -> Hand:
    """Read, parse and validate a `.hand` file, or a catalog hand by name (`"2F-2RR"`).

    A path that exists wins over a catalog name."""
    path = Path(source)
    try:
        exists = path.exists()
    except OSError:  # e.g. a name too long: parser.load says why it cannot be read
        exists = True
    if not exists:
        hands = catalog()
        bare = isinstance(source, str) and path.name == source  # a name, not a path with folders
        name = source.removesuffix(".hand") if bare else None
        if name in hands:
            return parser.load(hands[name])
        from .errors import DexgroupError, did_you_mean

        raise DexgroupError(f"no such file: {path}" + (f", and no catalog hand is called that{did_you_mean(name, hands)}"
                            " (`dexgroup catalog` lists them)" if bare else ""), path=str(path), label="no-file")
    try:
        return parser.load(path)
    except Exception as err:
        from .errors import DexgroupError, Note

        if isinstance(err, DexgroupError) and path.suffix.lower() in (".urdf", ".xml", ".mjcf"):  # a robot model
            err.notes.append(Note(f"{path.name} looks like a URDF or MJCF model: `dexgroup import {path} -o "
                                  f"{path.stem}.hand` writes it as a .hand file (`draw` takes the model itself)"))
        raise


def loads(text: str, path: str = "<string>") -> Hand:
    """Parse and validate `.hand` text; `path` names it in error messages."""
    return parse_text(text, path)


def verify(hand: Hand, claim: str | None = None, seeds=(0, 1, 2), progress=None):
    """The hand's numeric certificate and, given a claim (an expression in the
    paper's notation), how the claim compares with the object's displacement set.
    Returns (certificate, claim term or None, comparison or None). `progress(stage)`,
    if given, is called at each stage."""
    from .certificate.certify import certify, object_term
    from .certificate.compare import compare
    from .language.expressions import parse_term

    progress = progress or (lambda stage: None)
    term = None
    if claim is not None:
        term = parse_term(claim, path="<claim>")
        _check_claim_names(hand, term, claim)
    from .certificate.numeric import NumericLimit
    from .errors import DexgroupError

    progress("certificate")
    cert = certify(hand, seeds)
    try:
        if term is not None:
            progress("comparing the claim with the displacement set")
        comparison = compare(object_term(hand), term, hand, seeds) if term is not None else None
    except NumericLimit as exc:  # e.g. a claim with an intersection inside a product, singular at the grasp
        raise DexgroupError(f"the certificate cannot compare this claim honestly: {exc}", path="<claim>",
                            label="numeric-limit") from None
    return cert, term, comparison


def _check_claim_names(hand: Hand, term, text: str) -> None:
    """Every point, direction and named pitch a claim names must be the hand's, and a cross product's
    directions not parallel."""
    from .algebra.terms import Cross, Dir, LineDir, Pt, args_of
    from .errors import DexgroupError, Span, did_you_mean
    from .language.validate import declared_names

    points, directions = declared_names(hand)
    pitches = {j.pitch for f in hand.fingers for j in f.joints if isinstance(j.pitch, str)}  # the named ones

    for a in args_of(term):
        if isinstance(a, (Pt, LineDir)):
            names, known, kind = [a.name] if isinstance(a, Pt) else [a.p, a.q], points, "point"
        elif isinstance(a, (Dir, Cross)):
            names, known, kind = [a.name] if isinstance(a, Dir) else [a.u, a.v], directions, "direction"
        else:  # a pitch: a number, or one of the hand's named pitches
            names, known, kind = [a.value] if isinstance(a.value, str) else [], pitches, "named pitch"
        for n in names:
            if n not in known:
                # The name as a whole word: in `{S(C1)}·{S(C)}`, the C after `S(`, not C1's.
                import re

                m = re.search(rf"(?<![\w]){re.escape(n)}(?![\w]|\s*\()", text)  # not a subgroup S(…)
                col = (m.start() if m else text.find(n)) + 1
                raise DexgroupError(
                    f"the claim names '{n}', which is not a {kind}"
                    f" of hand \"{hand.name}\"{did_you_mean(n, known)}",
                    path="<claim>",
                    span=Span(line=1, column=col, end_line=1, end_column=col + len(n)),
                    text=text,
                    label="bad-expression",
                )
        if isinstance(a, LineDir) and a.p == a.q:
            col = text.find("line") + 1
            raise DexgroupError(f"line({a.p}, {a.q}) has no direction: its two points are the same", path="<claim>",
                                span=Span(line=1, column=col, end_line=1, end_column=col + 4), text=text,
                                label="degenerate-line")  # as in a .hand file
        if isinstance(a, Cross):  # u × v names a direction only where u ∦ v
            from .hand.model import DirectionName
            from .language.validate import geometry

            if geometry(hand).parallel(DirectionName(name=a.u), DirectionName(name=a.v)):
                col = text.find("cross") + 1
                raise DexgroupError(f"{a} names no direction: {a.u} and {a.v} are parallel in hand \"{hand.name}\"",
                                    path="<claim>", span=Span(line=1, column=col, end_line=1, end_column=col + 5),
                                    text=text, label="bad-expression")


def _finger_line(f) -> str:
    chain = " · ".join([*(joint_subgroup(j) for j in f.joints), contact_equivalent(f.contact)])
    dof = sum(j.dof for j in f.joints)
    n = len(f.joints)
    return f"finger {f.name}: {n} joint{'s' if n != 1 else ''} ({dof} dof), contact {f.contact.name} {f.contact.type}: {chain}"


def summary_text(hand: Hand) -> str:
    m = mobility(hand)
    lines = [f'hand "{hand.name}" ({hand.path}): {len(hand.fingers)} fingers, ok']
    lines += ["  " + _finger_line(f) for f in hand.fingers]
    lines.append(f"  structural mobility, eq. (2): {m}")
    for a in hand.actuations:
        lines.append(f"  actuate {a.name + ': ' if a.name else ''}{' '.join(r.text for r in a.axes)}")
    lines += [f"  {c}" for c in hand.couplings]
    return "\n".join(lines)


def summary_json(hand: Hand) -> dict:
    from .language.validate import resolve_axis

    return {
        "hand": hand.name,
        "file": hand.path,
        "fingers": [
            {
                "name": f.name,
                "joints": [
                    {"kind": j.kind, "point": j.point, "directions": [str(d) for d in j.directions],
                     "subgroup": joint_subgroup(j), "dof": j.dof}
                    for j in f.joints
                ],
                "contact": {"point": f.contact.name, "type": f.contact.type,
                            "equivalent": contact_equivalent(f.contact)},
                "axes": [a.name for a in f.axes()],
            }
            for f in hand.fingers
        ],
        "mobility": mobility(hand).model_dump(),
        "actuations": [
            {"name": a.name, "axes": [resolve_axis(hand, r)[0].name for r in a.axes]} for a in hand.actuations
        ],
        **({"couplings": [{"axis": c.axis.text, "terms": [{"ratio": r, "axis": ref.text} for r, ref in c.terms]}
                          for c in hand.couplings]} if hand.couplings else {}),
    }


MODEL_SUFFIXES = (".urdf", ".xml", ".mjcf")


def report(source, actuate: list[str] | None = None, options=None, analysis=None):
    """The report page of a hand (a `Hand`, a `.hand` file or catalog name, or a URDF or MJCF
    model, imported with `options`, an `importer.Options`, and drawn at its real geometry):
    the 3-D view with its screws and sliders, the derivation, the staged graphs, the
    actuation schemes. Returns a `render.page.Page` (`.html`, `.save(path)`; Jupyter shows it)."""
    from . import schemes_report as rep
    from .analysis import analyze
    from .drawing import drawing
    from .present.html import report_parts
    from .render.page import Page, page
    from .render.scene import scene
    from .schemes import minimal, survey

    geometry = where = None
    if isinstance(source, Hand):
        hand = source
    elif Path(source).suffix.lower() in MODEL_SUFFIXES:  # a robot model: drawn at its real geometry
        from .importer import Options, import_model

        imp = import_model(str(source), options or Options())
        hand, geometry = imp.hand, imp.witness
        where = f"the real geometry of {source} at its grasp configuration"
    else:
        hand = load(source)
    a = analysis if analysis is not None and not analysis.actuated else analyze(hand)
    u = analyze(hand, actuate=actuate) if actuate else None
    d = drawing(hand, actuate=actuate, geometry=geometry, analysis=a, where=where)
    m = mobility(hand)
    fewest = minimal(hand)
    header, sections = report_parts(a, u, d.geometry, d.notes, rep.schemes_text(hand, survey(hand, m.M), m, a.dim,
                                                                              limit=10),
                                    rep.minimal_text(hand, fewest, m, a.dim, limit=10))
    from importlib.metadata import version

    footer = (f"Written by dexgroup {version('dexgroup')}. The page fetches nothing: three.js r187 (MIT licence, in "
              "its script's first comment) and the page's own script and style are inlined, the mathematics is MathML.")
    title = f"dexgroup report: {hand.name}"
    view = scene(d)
    return Page(page(title, header, sections, view, footer), title, analysis=a, scene=view)
