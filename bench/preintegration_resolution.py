#!/usr/bin/env python3
"""How finely the pre-integration table (src/volvis/transfer/preintegration.h) must
quantise the transfer function's domain: the RMS error of a segment's opacity, over
random segments of a step of one voxel whose ends differ as neighbouring samples of the
data do, against the exact integral, for tables of N entries per axis looked up at the
nearest entry or interpolated bilinearly (what the renderer does).

    /usr/bin/python3 bench/preintegration_resolution.py

Errors are in units of 1/255, an 8-bit image's step.
"""
import functools
import math
import random

MAX_EXTINCTION = 13.8155  # as preintegration.cpp


def opacity(points, v):
    if v <= points[0][0]:
        return points[0][1]
    for (v0, a0), (v1, a1) in zip(points, points[1:]):
        if v <= v1:
            return a0 + (a1 - a0) * (v - v0) / (v1 - v0)
    return points[-1][1]


def extinction(a):
    return MAX_EXTINCTION if a >= 1 else min(-math.log1p(-a), MAX_EXTINCTION)


def segment_opacity(points, front, back, steps=400):
    """The exact opacity of a segment of one reference step, by the midpoint rule."""
    if front == back:
        return 1 - math.exp(-extinction(opacity(points, front)))
    mean = sum(extinction(opacity(points, front + (back - front) * (i + 0.5) / steps))
               for i in range(steps)) / steps
    return 1 - math.exp(-mean)


# name: (control points (value, opacity), domain, largest difference between ends)
CASES = {
    "thin peak 120..130 on 0..249 (nucleon)":
        ([(0, 0), (120, 0), (125, 0.9), (130, 0), (249, 0)], (0, 249), 20),
    "ct-bone on 0..3272 (CT head)":
        ([(0, 0), (1150, 0), (1350, 0.5), (3272, 1)], (0, 3272), 300),
    "ct-skin on 0..3272 (CT head)":
        ([(0, 0), (500, 0), (700, 0.3), (1150, 0.3), (1400, 0.8), (3272, 1)], (0, 3272),
         300),
}


def segments(points, lo, hi, spread, count=1500):
    random.seed(1)
    found = []
    while len(found) < count:
        centre = random.uniform(lo, hi)
        ends = [min(max(centre + random.uniform(-spread, spread), lo), hi) for _ in "fb"]
        exact = segment_opacity(points, *ends)
        if exact > 0:
            found.append((*ends, exact))
    return found


def main():
    for name, (points, (lo, hi), spread) in CASES.items():
        cases = segments(points, lo, hi, spread)
        for lookup in ("nearest", "bilinear"):
            row = []
            for n in (128, 256, 512):
                at = functools.lru_cache(None)(lambda i, j: segment_opacity(
                    points, lo + (hi - lo) * i / (n - 1), lo + (hi - lo) * j / (n - 1), 100))

                def table(front, back):
                    x, y = ((v - lo) / (hi - lo) * (n - 1) for v in (front, back))
                    if lookup == "nearest":
                        return at(round(x), round(y))
                    i, j = min(int(x), n - 2), min(int(y), n - 2)
                    fx, fy = x - i, y - j
                    return (at(i, j) * (1 - fx) * (1 - fy) + at(i + 1, j) * fx * (1 - fy) +
                            at(i, j + 1) * (1 - fx) * fy + at(i + 1, j + 1) * fx * fy)

                error = math.sqrt(sum((table(f, b) - e) ** 2 for f, b, e in cases) /
                                  len(cases))
                row.append(f"N={n}: {255 * error:5.2f}")
            print(f"{name:40s} {lookup:8s} " + "  ".join(row))


if __name__ == "__main__":
    main()
