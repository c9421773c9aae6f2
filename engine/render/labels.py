"""Labels placed without overlap: where to put each text box of a picture, near what it names.

`place` is geometry only, in the picture's own 2-D units (display pixels for matplotlib): each
label has an anchor (the point it names) and a size; labels are placed in the order given (the
most important first), each at the first position of a spiral of candidates around its anchor
where its box overlaps no box placed before it, no box already taken (a title, a caption) and
stays inside the frame. A label that finds no such position within the spiral is left out
(None): the picture lists it instead. A label placed away from its anchor gets a leader line.
"""

from __future__ import annotations

import math

Box = tuple[float, float, float, float]  # x0, y0, x1, y1


def overlaps(a: Box, b: Box, gap: float = 0.0) -> bool:
    return a[0] < b[2] + gap and b[0] < a[2] + gap and a[1] < b[3] + gap and b[1] < a[3] + gap


def _inside(b: Box, frame: Box) -> bool:
    return b[0] >= frame[0] and b[1] >= frame[1] and b[2] <= frame[2] and b[3] <= frame[3]


def candidates(anchor: tuple[float, float], size: tuple[float, float], rings: int, pad: float):
    """Boxes near the anchor, nearest first: beside it (right, left, above, below, the four
    diagonals), then on rings farther out, twelve positions a ring."""
    (x, y), (w, h) = anchor, size
    beside = [(x + pad, y - h / 2), (x - pad - w, y - h / 2), (x - w / 2, y + pad), (x - w / 2, y - pad - h),
              (x + pad, y + pad), (x - pad - w, y + pad), (x + pad, y - pad - h), (x - pad - w, y - pad - h)]
    for x0, y0 in beside:
        yield (x0, y0, x0 + w, y0 + h)
    step = max(h, 1.0) * 1.2
    for ring in range(1, rings + 1):
        r = pad + ring * step
        for k in range(12):
            t = 2 * math.pi * k / 12
            cx, cy = x + (r + w / 2) * math.cos(t), y + (r + h / 2) * math.sin(t)
            yield (cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)


def place(anchors, sizes, frame: Box, taken=(), rings: int = 10, pad: float = 3.0, gap: float = 1.0) -> list:
    """The box of each label (None: no room near its anchor), so that no two overlap."""
    placed: list[Box] = list(taken)
    out = []
    for anchor, size in zip(anchors, sizes):
        box = next((b for b in candidates(anchor, size, rings, pad)
                    if _inside(b, frame) and not any(overlaps(b, o, gap) for o in placed)), None)
        out.append(box)
        if box is not None:
            placed.append(box)
    return out


def far(anchor: tuple[float, float], box: Box, pad: float = 3.0) -> bool:
    """Is the box placed away from its anchor (so that a leader line should join them)?"""
    dx = max(box[0] - anchor[0], 0.0, anchor[0] - box[2])
    dy = max(box[1] - anchor[1], 0.0, anchor[1] - box[3])
    return math.hypot(dx, dy) > 2.5 * pad
