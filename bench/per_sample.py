#!/usr/bin/env python3
"""The cost per sample against the volume's size, from `volvis bench --large [--huge]
--json FILE` runs.

    bench/per_sample.py RUN.json [RUN.json ...]

For each case of a CT-like volume of n^3 (ct-like-N, uint16, and ct-like-N-u8) it takes
the nanoseconds per sample of every view (a frame's time over the samples it took), the
median of each view over the runs, and prints a Markdown table: per mode, voxel type and
image size family (512^2, the same view at every size, and (n/2)^2, rays as many voxels
apart at every size: 3.5, the image spanning the volume's diagonal), the median over the views of the ns per sample at each size, and the
ratio to 512^3's cost in the same view, as the minimum and median over the views.
"""

import json
import re
import statistics
import sys

CASE = re.compile(r"^ct-like-(\d+)(-u8)?/([a-z-]+)/linear/(\d+)$")


def main(paths):
    # (mode, type, family, n) -> per view, the ns per sample of every run
    costs = {}
    for path in paths:
        with open(path) as f:
            results = json.load(f)["results"]
        for r in results:
            m = CASE.match(r["name"])
            if not m or "frames_samples" not in r:
                continue
            n, size = int(m.group(1)), int(m.group(4))
            # 512^2 on 1024^3 is of both families.
            families = [f for f, s in (("512^2", 512), ("(n/2)^2", n // 2)) if size == s]
            for family in families:
                key = (m.group(3), "uint8" if m.group(2) else "uint16", family, n)
                views = costs.setdefault(key, [[] for _ in r["frames_ms"]])
                for view, (ms, samples) in enumerate(
                        zip(r["frames_ms"], r["frames_samples"])):
                    views[view].append(ms * 1e6 / samples)
    medians = {k: [statistics.median(v) for v in views] for k, views in costs.items()}
    sizes = sorted({k[3] for k in medians})
    head = ["mode", "voxels", "image"] + [f"{n}^3 ns/sample" for n in sizes]
    head += [f"{n}^3 / 512^3 (min, median)" for n in sizes if n != 512]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for mode, voxels, family in sorted({k[:3] for k in medians}):
        base = medians.get((mode, voxels, family, 512))
        row = [mode, voxels, family]
        for n in sizes:
            v = medians.get((mode, voxels, family, n))
            row.append(f"{statistics.median(v):.2f}" if v else "")
        for n in sizes:
            if n == 512:
                continue
            v = medians.get((mode, voxels, family, n))
            if not v or not base:
                row.append("")
                continue
            ratios = [a / b for a, b in zip(v, base)]
            row.append(f"{min(ratios):.2f}, {statistics.median(ratios):.2f}")
        print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
