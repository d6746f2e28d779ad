"""Line sets for comparing stroke order with vpype's `linesort`.

Writes, for every set, `sets/NAME.txt` (one stroke a line: x0 y0 x1 y1 ... of its points)
and `sets/NAME.svg` (the same polylines, user units = the numbers in the text file).
Deterministic (fixed seeds); the files are committed, so nothing needs rerunning.

    python3 generate.py
"""

import math
import pathlib
import random

HERE = pathlib.Path(__file__).resolve().parent
SIZE = 1000.0  # the square the sets fill, user units


def random_lines(rng, count, max_length):
    """Short straight lines scattered uniformly."""
    out = []
    for _ in range(count):
        x, y = rng.uniform(0, SIZE), rng.uniform(0, SIZE)
        a, r = rng.uniform(0, 2 * math.pi), rng.uniform(0, max_length)
        out.append([(x, y), (x + r * math.cos(a), y + r * math.sin(a))])
    return out


def hatching(rng, rows, columns):
    """Cells of a grid each hatched by three parallel lines, in shuffled order and
    direction (what a plotter file of filled shapes looks like)."""
    cell = SIZE / max(rows, columns)
    out = []
    for i in range(rows):
        for j in range(columns):
            x0, y0 = j * cell, i * cell
            for k in range(3):
                y = y0 + (k + 1) * cell / 4
                line = [(x0 + 0.1 * cell, y), (x0 + 0.9 * cell, y)]
                if rng.random() < 0.5:
                    line.reverse()
                out.append(line)
    rng.shuffle(out)
    return out


def clusters(rng, count, per_cluster):
    """Clusters of small curved strokes (like letters of a text), clusters shuffled."""
    out = []
    for _ in range(count):
        cx, cy = rng.uniform(50, SIZE - 50), rng.uniform(50, SIZE - 50)
        for _ in range(per_cluster):
            x, y = cx + rng.gauss(0, 12), cy + rng.gauss(0, 12)
            a = rng.uniform(0, 2 * math.pi)
            points = [
                (x + 8 * math.cos(a + t / 4) * (1 + t / 8), y + 8 * math.sin(a + t / 4))
                for t in range(5)
            ]
            out.append(points)
    rng.shuffle(out)
    return out


SETS = {
    "random-300": lambda rng: random_lines(rng, 300, 40.0),
    "random-1000": lambda rng: random_lines(rng, 1000, 30.0),
    "random-3000": lambda rng: random_lines(rng, 3000, 20.0),
    "hatching-20x20": lambda rng: hatching(rng, 20, 20),
    "clusters-150x8": lambda rng: clusters(rng, 150, 8),
}


def write(name, lines):
    sets = HERE / "sets"
    sets.mkdir(exist_ok=True)
    with open(sets / f"{name}.txt", "w") as f:
        for line in lines:
            f.write(" ".join(f"{v:.6f}" for p in line for v in p) + "\n")
    with open(sets / f"{name}.svg", "w") as f:
        # A page with a margin: vpype crops to the page, and a translation by the margin
        # changes no distance.
        f.write(
            f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * SIZE:g}" height="{2 * SIZE:g}" '
            f'viewBox="{-SIZE / 2:g} {-SIZE / 2:g} {2 * SIZE:g} {2 * SIZE:g}">\n'
        )
        for line in lines:
            points = " ".join(f"{x:.6f},{y:.6f}" for x, y in line)
            f.write(f'<polyline points="{points}" fill="none" stroke="black"/>\n')
        f.write("</svg>\n")


if __name__ == "__main__":
    for seed, (name, make) in enumerate(SETS.items()):
        write(name, make(random.Random(seed)))
        print(f"wrote sets/{name}.txt and .svg")
