#!/usr/bin/env python3
"""Reference strokes for scriber's SVG reader, computed with an independent SVG library.

svgelements (pure Python, its own parser, its own transforms and units, and exact elliptical
arcs rather than Bezier approximations) reads each test drawing; every subpath becomes a
stroke, sampled densely along its true curves; the drawing is placed on the wall by scriber's
documented rule: scale uniformly so the exact bounding box of the geometry has the asked
width, put the box's centre at `center`, flip y (SVG y points down, the wall's up points up).

The output JSON (one file per drawing, in crates/scriber/tests/data/svg/) is what
crates/scriber/tests/it/drawing/svg_reference.rs compares scriber's strokes with, so tests need no
Python. Regenerate with:

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install -r scripts/svg-reference/requirements.txt
    /tmp/venv/bin/python scripts/svg-reference/make_reference.py
"""

import json
import math
import pathlib

import svgelements
from svgelements import SVG, Arc, Close, CubicBezier, Line, Move, Path, QuadraticBezier, Shape

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "crates/scriber/tests/data/svg"

# (drawing, output name, width in m, centre in m, chord tolerance in m for the Rust side)
CASES = [
    (OUT / "reference.svg", "reference.ref.json", 0.2, [0.1, -0.05], 1e-4),
    (ROOT / "examples/logo.svg", "logo.ref.json", 0.08, [0.0, 0.3], 1e-4),
]

# Samples along each curve piece; the script checks that the samples' own chords stay
# within SAMPLING_SAG of the true curve, so the reference is far finer than any tolerance.
SAMPLES = 1200
SAMPLING_SAG = 1e-7  # m


def subpaths(svg):
    """Every subpath of every visible shape, in document order, transforms applied."""
    for element in svg.elements():
        if not isinstance(element, Shape):
            continue
        if element.values.get("visibility") == "hidden":
            continue
        path = Path(element)
        path.reify()
        for subpath in path.as_subpaths():
            pieces = [s for s in subpath if not isinstance(s, Move)]
            if pieces:
                yield pieces


def samples(piece):
    if isinstance(piece, (Line, Close)):
        if piece.start == piece.end:
            return [], []
        return [piece.start, piece.end], []
    ts = [i / SAMPLES for i in range(SAMPLES + 1)]
    mids = [(i + 0.5) / SAMPLES for i in range(SAMPLES)]
    return [piece.point(t) for t in ts], [piece.point(t) for t in mids]


def distance_to_segment(p, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)


def make(source, name, width, center, tolerance):
    svg = SVG.parse(str(source), reify=True)
    strokes = list(subpaths(svg))
    boxes = [piece.bbox() for stroke in strokes for piece in stroke]
    x0 = min(b[0] for b in boxes)
    y0 = min(b[1] for b in boxes)
    x1 = max(b[2] for b in boxes)
    y1 = max(b[3] for b in boxes)
    scale = width / (x1 - x0)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2

    def wall(p):
        return [center[0] + scale * (p.x - cx), center[1] - scale * (p.y - cy)]

    out_strokes = []
    largest_radius = 0.0
    worst_sag = 0.0
    for stroke in strokes:
        points = []
        for piece in stroke:
            if isinstance(piece, Arc):
                largest_radius = max(largest_radius, abs(piece.rx) * scale, abs(piece.ry) * scale)
            ps, mids = samples(piece)
            ps = [wall(p) for p in ps]
            for i, m in enumerate(mids):
                worst_sag = max(worst_sag, distance_to_segment(wall(m), ps[i], ps[i + 1]))
            for p in ps:
                if not points or points[-1] != p:
                    points.append(p)
        if len(points) > 1:
            out_strokes.append([[round(x, 10), round(y, 10)] for x, y in points])
    assert worst_sag < SAMPLING_SAG, f"{source}: reference chords sag {worst_sag} m"
    reference = {
        "source": str(source.relative_to(ROOT)),
        "made_by": f"scripts/svg-reference/make_reference.py, svgelements {svgelements.SVGELEMENTS_VERSION}",
        "width": width,
        "center": center,
        "tolerance": tolerance,
        "bounding_box_svg_units": [x0, y0, x1, y1],
        "largest_arc_radius": largest_radius,
        "sampling_sag": SAMPLING_SAG,
        "strokes": out_strokes,
    }
    (OUT / name).write_text(json.dumps(reference, separators=(",", ":")) + "\n")
    print(f"{name}: {len(out_strokes)} strokes, {sum(map(len, out_strokes))} points, "
          f"sag {worst_sag:.2e} m, largest arc radius {largest_radius:.4f} m")


for case in CASES:
    make(*case)
