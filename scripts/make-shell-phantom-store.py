#!/usr/bin/env python3
"""Writes a large OME-Zarr store without holding the volume in memory, for measuring the
viewer on big data: an N^3 uint8 phantom of three nested spherical shells about the
centre (skin 60 from 0.45 N, bone 220 from 0.40 N, brain 110 inside 0.34 N, air 0
outside), with the pyramid that `volvis convert` writes (64^3 chunks, dimension
separator "/", level k of spacing 2^k, down to a level that fits one chunk), each level
the phantom sampled at the centres of its voxels' 2^k blocks. Chunks of air are left
out (a missing chunk reads as the fill value 0); the others are zlib-compressed.

Usage: scripts/make-shell-phantom-store.py N OUT.ome.zarr   (OUT must not exist)
"""
import json
import math
import os
import sys
import zlib

CHUNK = 64
# (radius as a fraction of N, value inside it), outermost first.
SHELLS = [(0.45, 60), (0.40, 220), (0.34, 110)]


def value_at_distance(d2, radii2):
    value = 0
    for r2, v in radii2:
        if d2 < r2:
            value = v
    return value


def write_level(out, level, n):
    scale = 1 << level
    dims = (n + scale - 1) // scale
    chunks = (dims + CHUNK - 1) // CHUNK
    folder = os.path.join(out, str(level))
    os.makedirs(folder)
    with open(os.path.join(folder, ".zarray"), "w") as f:
        json.dump({"chunks": [CHUNK] * 3, "compressor": {"id": "zlib", "level": 1},
                   "dimension_separator": "/", "dtype": "|u1", "fill_value": 0,
                   "filters": None, "order": "C", "shape": [dims] * 3,
                   "zarr_format": 2}, f)
    # Level-0 coordinates of a voxel's block centre, relative to the volume's centre.
    centre = (n - 1) / 2.0
    def coordinate(i):
        return i * scale + (scale - 1) / 2.0 - centre
    radii2 = [((fraction * n) ** 2, v) for fraction, v in SHELLS]
    constant = {}
    for cz in range(chunks):
        for cy in range(chunks):
            for cx in range(chunks):
                lo = [coordinate(c * CHUNK) for c in (cx, cy, cz)]
                hi = [coordinate(min(c * CHUNK + CHUNK, dims) - 1) for c in (cx, cy, cz)]
                near2 = sum(0.0 if a <= 0.0 <= b else min(a * a, b * b)
                            for a, b in zip(lo, hi))
                far2 = sum(max(a * a, b * b) for a, b in zip(lo, hi))
                v_near = value_at_distance(near2, radii2)
                v_far = value_at_distance(far2, radii2)
                if v_near == v_far and all(
                        (near2 < r2) == (far2 < r2) for r2, _ in radii2):
                    if v_near == 0:
                        continue  # air: the fill value
                    if v_near not in constant:
                        constant[v_near] = zlib.compress(bytes([v_near]) * CHUNK ** 3, 1)
                    data = constant[v_near]
                else:
                    rows = []
                    for z in range(CHUNK):
                        dz = coordinate(cz * CHUNK + z)
                        for y in range(CHUNK):
                            dy = coordinate(cy * CHUNK + y)
                            rows.append(row(cx, dy * dy + dz * dz, coordinate, radii2))
                    data = zlib.compress(b"".join(rows), 1)
                path = os.path.join(folder, str(cz), str(cy))
                os.makedirs(path, exist_ok=True)
                with open(os.path.join(path, str(cx)), "wb") as f:
                    f.write(data)
    return dims


def row(cx, d2_yz, coordinate, radii2):
    # The 64 voxels of a chunk's row as runs between the shells' crossings.
    values = bytearray(CHUNK)
    x0 = coordinate(cx * CHUNK)
    step = coordinate(cx * CHUNK + 1) - x0
    for r2, v in radii2:
        rest = r2 - d2_yz
        if rest <= 0.0:
            continue
        half = math.sqrt(rest)
        # Voxels with |x| < half: x0 + i step in (-half, half).
        first = max(0, math.floor((-half - x0) / step) + 1)
        last = min(CHUNK - 1, math.ceil((half - x0) / step) - 1)
        if first <= last:
            values[first:last + 1] = bytes([v]) * (last + 1 - first)
    return bytes(values)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[-1])
    n, out = int(sys.argv[1]), sys.argv[2]
    if os.path.exists(out):
        sys.exit(f"{out}: exists")
    os.makedirs(out)
    datasets = []
    level = 0
    while True:
        dims = write_level(out, level, n)
        scale = float(1 << level)
        datasets.append({"path": str(level), "coordinateTransformations": [
            {"type": "scale", "scale": [scale] * 3}]})
        if dims <= CHUNK:
            break
        level += 1
    with open(os.path.join(out, ".zgroup"), "w") as f:
        json.dump({"zarr_format": 2}, f)
    with open(os.path.join(out, ".zattrs"), "w") as f:
        json.dump({"multiscales": [{
            "version": "0.4", "name": "shells",
            "axes": [{"name": a, "type": "space"} for a in "zyx"],
            "datasets": datasets}]}, f)


if __name__ == "__main__":
    main()
