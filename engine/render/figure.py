"""Rendering a `Drawing` (render/drawing.py) with matplotlib, headless (the Agg and SVG canvases,
no pyplot).

Only this module imports matplotlib, so the rest of dexgroup starts without it. Every
label is kept as text in the SVG (`svg.fonttype: none`), and the labels of a PNG or PDF
go into its metadata, so a file can be searched for the `.hand` names it shows.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from ..errors import DexgroupError, require
from .labels import far, place

FREE, UNCONTROLLED = "tab:blue", "tab:red"  # the object's free motions, and those the actuators leave

FORMATS = ("svg", "png", "pdf")
JOINT, LINK, CONTACT, NORMAL = "tab:gray", "0.25", "black", "tab:green"


def _perp(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = np.cross(u, np.eye(3)[np.argmin(np.abs(u))])
    a /= np.linalg.norm(a)
    return a, np.cross(u, a)


def _arc(center, u, r, turns=0.75, helix_pitch=0.0, n=40):
    """Points of a circular arc (or a helix) around the axis u through center."""
    a, b = _perp(np.asarray(u))
    t = np.linspace(0, 2 * np.pi * turns, n)
    return (np.asarray(center)[None, :] + r * (np.cos(t)[:, None] * a + np.sin(t)[:, None] * b)
            + (helix_pitch * t / (2 * np.pi))[:, None] * np.asarray(u))


def _arrow(ax, p, v, color, lw=1.5, ls="-"):
    ax.quiver(*p, *v, color=color, linewidth=lw, linestyle=ls, arrow_length_ratio=0.18)


def _glyph(ax, center, u, r, color, pitch=None):
    """The rotation glyph: three quarters of a circle about the axis, with an arrow tip."""
    pts = _arc(center, u, r, helix_pitch=(pitch or 0.0) * r if pitch else 0.0, turns=1.5 if pitch else 0.75)
    ax.plot(*pts.T, color=color, linewidth=1)
    tip, before = pts[-1], pts[-4]
    _arrow(ax, before, (tip - before) * 1.2, color, lw=1)


class Figure3D:
    """matplotlib's Figure of a drawing, which Jupyter shows as the picture (its SVG), not as
    `<Figure size 800x700 with 1 Axes>`: made by `figure`, a Figure in every other respect."""


def _figure_class():
    from matplotlib.figure import Figure

    global Figure3D
    if not issubclass(Figure3D, Figure):
        Figure3D = type("Figure3D", (Figure,), {"__doc__": Figure3D.__doc__, "_repr_svg_": _figure_svg,
                                                  "_repr_png_": _figure_png})
    return Figure3D


def _figure_svg(fig) -> str:
    from matplotlib import rc_context

    buf = io.StringIO()
    with rc_context({"svg.fonttype": "none", "svg.hashsalt": "dexgroup"}):
        fig.savefig(buf, format="svg")
    return buf.getvalue()


def _figure_png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()


# Where the picture's parts go, in figure fractions: the title at the top, the caption (the full
# expressions) and the list of what found no room below the 3-D axes, the geometry at the foot.
AXES = (0.0, 0.16, 1.0, 0.76)
TITLE_Y, CAPTION_Y, FOOT_Y = 0.975, 0.15, 0.012
TITLE_SIZE, LABEL_SIZE, CAPTION_SIZE = 11.0, 8.0, 8.0


def figure(d, size=(8.0, 7.0)):
    require("matplotlib", "drawing", "<drawing>")
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = _figure_class()(figsize=size)
    FigureCanvasAgg(fig)
    ax = fig.add_axes(AXES, projection="3d")
    pts = np.array([p for e in d.elements for p in e.points])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    # equal scale on the three axes, each only as long as the hand needs
    mid = (lo + hi) / 2
    half = np.maximum((hi - lo) / 2, 0.3 * max((hi - lo).max() / 2, 1e-6)) * 1.05
    L = d.scale
    r = 0.08 * L
    labels: list[tuple[int, np.ndarray, str, dict]] = []  # (priority: lower first, where, text, style)
    for e in d.elements:
        P = np.array(e.points)
        if e.kind == "frame":
            _arrow(ax, P[0], P[1] - P[0], "black", lw=1)
            labels.append((4, P[1], e.label, {"color": "black", "fontsize": LABEL_SIZE + 1}))
        elif e.kind == "palm":
            ax.scatter(*P.T, color="black", marker="s", s=30)
            labels.append((5, P[0], "palm", {"color": "black"}))
        elif e.kind == "link":
            ax.plot(*P[:2].T, color=LINK, linewidth=1, linestyle=":")  # from the palm's origin to the first joint
            ax.plot(*P[1:].T, color=LINK, linewidth=2.5, solid_capstyle="round")
        elif e.kind == "joint":
            u = np.array(e.direction) if e.direction is not None else None
            if e.motion == "translation":
                _arrow(ax, P[0], P[1] - P[0], JOINT, lw=2)
            elif e.motion in ("rotation", "helical"):
                ax.plot(*P.T, color=JOINT, linewidth=1.5, linestyle="-.")
                _glyph(ax, P.mean(axis=0) + 0.3 * (P[1] - P[0]), u, r, JOINT,
                       pitch=np.sign(e.pitch) * 0.5 if e.pitch else None)
            elif e.motion in ("universal", "spherical"):
                ax.scatter(*P.T, color=JOINT, s=60 if e.motion == "spherical" else 25, edgecolors="black")
            if e.label:
                labels.append((2, P.mean(axis=0), e.label, {"color": "0.3"}))
        elif e.kind == "contact":
            ax.scatter(*P.T, color=CONTACT, s=30)
            labels.append((0, P[0], e.label, {"color": CONTACT, "fontsize": LABEL_SIZE + 1, "fontweight": "bold"}))
        elif e.kind == "normal":
            _arrow(ax, P[0], P[1] - P[0], NORMAL, lw=1)
            if e.label:
                labels.append((3, P[1], e.label, {"color": NORMAL}))
        elif e.kind == "object":
            closed = np.vstack([P, P[:1]]) if len(P) > 2 else P
            ax.plot(*closed.T, color="tab:orange", linewidth=1, linestyle="--", alpha=0.7)
            labels.append((5, P.mean(axis=0), "object", {"color": "tab:orange"}))
    ax.set_xlim(mid[0] - half[0], mid[0] + half[0])
    ax.set_ylim(mid[1] - half[1], mid[1] + half[1])
    ax.set_zlim(mid[2] - half[2], mid[2] + half[2])
    ax.set_box_aspect(tuple(half), zoom=1.5)
    ax.set_axis_off()  # the palm frame gives the directions; a grid would only clutter
    labels += _motions(ax, d, L, r)
    taken = _words(fig, d)
    fig.canvas.draw()  # the 3-D projection is fixed once drawn: labels are placed where their points land
    _place(fig, ax, sorted(labels, key=lambda x: x[0]), taken)
    return fig


def _words(fig, d) -> list:
    """The title (one line: the hand and each result's status word, shrunk to fit), the caption
    (the full expressions, wrapped to the width) and the geometry's line; their boxes, which no
    label may cover."""
    import textwrap

    renderer = fig.canvas.get_renderer()
    title = fig.text(0.5, TITLE_Y, d.title, ha="center", va="top", fontsize=TITLE_SIZE)
    width = fig.bbox.width * 0.96
    while title.get_window_extent(renderer).width > width and title.get_fontsize() > 6:
        title.set_fontsize(title.get_fontsize() - 0.5)
    sample = "free motions of the object: {G(y)}·{R(C1, line(C1,C2))} (dim 4"  # a typical line's characters
    probe = fig.text(0, 0, sample, fontsize=CAPTION_SIZE)
    chars = int(0.95 * len(sample) * width / probe.get_window_extent(renderer).width)  # what a caption line holds
    probe.remove()
    lines = [line for note in d.notes for line in textwrap.wrap(note, chars, subsequent_indent="    ")]
    caption = fig.text(0.02, CAPTION_Y, "\n".join(lines), ha="left", va="top", fontsize=CAPTION_SIZE)
    foot = fig.text(0.01, FOOT_Y, d.geometry, fontsize=7, color="0.4")
    return [t.get_window_extent(renderer) for t in (title, caption, foot)]


def _place(fig, ax, labels, taken) -> None:
    """Each label at the first place near its point where it covers no other text (labels.place),
    with a leader line where it stands away from it; those that find no room are listed at the
    foot instead ("also: …"), so that no two texts of the picture overlap."""
    from matplotlib.lines import Line2D
    from mpl_toolkits.mplot3d import proj3d


    renderer = fig.canvas.get_renderer()
    W, H = fig.bbox.width, fig.bbox.height
    # a label stays legible over the lines it crosses (a backing, not a stroke: text stays text in an SVG)
    halo = {"boxstyle": "square,pad=0.05", "facecolor": "white", "edgecolor": "none", "alpha": 0.75}
    anchors, sizes = [], []
    for _, xyz, text, style in labels:
        x, y, _ = proj3d.proj_transform(*xyz, ax.get_proj())
        anchors.append(tuple(ax.transData.transform((x, y))))
        probe = fig.text(0, 0, text, **{"fontsize": LABEL_SIZE, **style})
        bb = probe.get_window_extent(renderer)
        probe.remove()
        sizes.append((bb.width, bb.height))
    ax_box = ax.get_window_extent(renderer)
    frame = (2.0, ax_box.y0, W - 2.0, ax_box.y1)
    boxes = place(anchors, sizes, frame, [(b.x0, b.y0, b.x1, b.y1) for b in taken])
    left_out = []
    for (_, _, text, style), anchor, box in zip(labels, anchors, boxes):
        if box is None:
            left_out.append(text)
            continue
        fig.text(box[0] / W, box[1] / H, text, ha="left", va="bottom", bbox=halo,
                 **{"fontsize": LABEL_SIZE, **style})
        if far(anchor, box):
            end = (min(max(anchor[0], box[0]), box[2]), min(max(anchor[1], box[1]), box[3]))
            fig.add_artist(Line2D([anchor[0] / W, end[0] / W], [anchor[1] / H, end[1] / H], transform=fig.transFigure,
                                  linewidth=0.5, color=style.get("color", "0.3"), alpha=0.6))
    if left_out:
        import textwrap

        line = "not labelled in the picture, for want of room: " + ", ".join(dict.fromkeys(left_out))
        fig.text(0.02, FOOT_Y + 0.025, "\n".join(textwrap.wrap(line, 150)), fontsize=7, color="0.3")


def _motions(ax, d, L: float, r: float) -> list:
    """The free motions as screw axes: a rotation a long line through its point, a
    translation an arrow, a screw a line with a helix and its pitch; uncontrolled ones red.
    Returns their labels, one per factor, near the end of the line (free) or its start
    (uncontrolled), as free and uncontrolled motions may share an axis."""
    seen: dict[str, int] = {}
    out = []
    for e in d.find("motion"):
        color = UNCONTROLLED if e.role == "uncontrolled" else FREE
        u = np.array(e.direction)
        key = e.role + (e.name if e.name.startswith("twist") else e.term)
        k = seen.get(key, 0)
        seen[key] = k + 1
        a, b = np.array(e.points[1]), np.array(e.points[2])
        if e.motion == "translation":
            _arrow(ax, a, b - a, color, lw=2)
            at = b
        else:
            ax.plot(*np.array([a, b]).T, color=color, linewidth=2.4 if e.role == "uncontrolled" else 1.6)
            _glyph(ax, b - 0.3 * L * u, u, 1.5 * r, color, pitch=e.pitch)
            at = a + (0.12 if e.role == "uncontrolled" else 0.88) * (b - a)
        if k == 0:  # one label per factor
            text = e.name if e.name.startswith("twist") else e.term
            if e.motion == "helical" and e.pitch is not None and e.name.startswith("twist"):
                text += f" (pitch {e.pitch:.3g})"
            if e.role == "uncontrolled":
                text = "uncontrolled: " + text
            out.append((1, at, text, {"color": color}))
    return out


def _metadata_names(d) -> str:
    return "; ".join(dict.fromkeys([d.title, *d.notes, *d.names()]))


def save(d, path: str) -> None:
    fmt = Path(path).suffix.lstrip(".").lower()
    if fmt not in FORMATS:
        raise DexgroupError(f"cannot draw as '.{fmt}': use .svg, .png or .pdf", path=path, label="bad-output")
    fig = figure(d)
    from matplotlib import rc_context

    meta = {"svg": {"Title": d.title, "Description": _metadata_names(d), "Date": None},  # no date: same file each run
            "png": {"Title": d.title, "Description": _metadata_names(d)},
            "pdf": {"Title": d.title, "Subject": _metadata_names(d), "CreationDate": None}}[fmt]
    with rc_context({"svg.fonttype": "none", "svg.hashsalt": "dexgroup"}):  # text stays text; stable ids
        fig.savefig(path, format=fmt, metadata=meta, dpi=110)


def svg(d) -> str:
    return _figure_svg(figure(d))
