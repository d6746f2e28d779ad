"""Pen-up travel of vpype's `linesort` (greedy, and with `--two-opt`) on the line sets of
`generate.py`; writes `vpype.csv`.

Needs vpype (`python3 -m venv venv && venv/bin/pip install vpype`):

    venv/bin/python vpype_compare.py

vpype measures pen-up travel as the distance from the end of each line to the start of
the next (`LineCollection.pen_up_length`), the first line's start free: what scriber's
`PenStart::Free` minimises. The file-order travel vpype reports is checked against the one
computed here from the text files, so both read the same lines.
"""

import csv
import math
import pathlib
import time

import vpype
import vpype_cli

HERE = pathlib.Path(__file__).resolve().parent


def file_order_travel(path):
    strokes = [list(map(float, line.split())) for line in open(path)]
    return sum(
        math.hypot(b[0] - a[-2], b[1] - a[-1]) for a, b in zip(strokes, strokes[1:])
    )


def pen_up(doc):
    return doc.pen_up_length()


def main():
    rows = []
    for svg in sorted((HERE / "sets").glob("*.svg")):
        name = svg.stem
        original = vpype_cli.execute(f"read '{svg}'")
        expected = file_order_travel(svg.with_suffix(".txt"))
        assert math.isclose(pen_up(original), expected, rel_tol=1e-9), (
            name,
            pen_up(original),
            expected,
        )
        row = {"set": name, "strokes": len(original.layers[1]), "file_order": expected}
        for label, command in [("greedy", "linesort"), ("two_opt", "linesort --two-opt")]:
            started = time.perf_counter()
            doc = vpype_cli.execute(f"read '{svg}' {command}")
            row[f"vpype_{label}_s"] = round(time.perf_counter() - started, 3)
            row[f"vpype_{label}"] = pen_up(doc)
        rows.append(row)
        print(row)
    with open(HERE / "vpype.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f"vpype {vpype.__version__}: wrote vpype.csv")


if __name__ == "__main__":
    main()
