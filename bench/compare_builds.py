#!/usr/bin/env python3
"""Times every case of `volvis bench` with two volvis executables in turns and prints,
per case, the median frame time of each and their ratio (new / old), then the minimum,
median and maximum ratio. Each round runs every suite volume in its own process, once
per executable, in an order that swaps from one volume and round to the next (A B B A),
so that both share the machine's drift.

Usage: bench/compare_builds.py OLD_VOLVIS NEW_VOLVIS [--rounds N] [--frames N]
                               [--datasets DIR] [--filter REGEX]
"""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from collections import defaultdict
from pathlib import Path


def run(exe, volume, frames, datasets, extra_filter, out):
    pattern = f"^{volume}/" + (f".*{extra_filter}" if extra_filter else "")
    subprocess.run([exe, "bench", "--frames", str(frames), "--datasets", datasets,
                    "--filter", pattern, "--json", out], check=True,
                   stdout=subprocess.DEVNULL)
    report = json.loads(Path(out).read_text())
    return {r["name"]: r["median_ms"] for r in report["results"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--frames", type=int, default=5)
    parser.add_argument("--datasets", default="../shared/datasets")
    parser.add_argument("--filter", default="")
    a = parser.parse_args()
    names = subprocess.run([a.new, "bench", "--list"], check=True, capture_output=True,
                           text=True).stdout.split()
    volumes = list(dict.fromkeys(n.split("/")[0] for n in names))
    times = {"old": defaultdict(list), "new": defaultdict(list)}
    with tempfile.TemporaryDirectory() as tmp:
        out = str(Path(tmp) / "bench.json")
        turn = 0
        for round_ in range(a.rounds):
            for volume in volumes:
                order = ["old", "new"] if turn % 2 == 0 else ["new", "old"]
                turn += 1
                for who in order:
                    exe = a.old if who == "old" else a.new
                    for case, ms in run(exe, volume, a.frames, a.datasets, a.filter,
                                        out).items():
                        times[who][case].append(ms)
            print(f"round {round_ + 1} of {a.rounds} done", file=sys.stderr)
    ratios = []
    print("| case | old ms | new ms | new / old |")
    print("|---|---|---|---|")
    for case in names:
        if case not in times["new"] or case not in times["old"]:
            continue
        old = statistics.median(times["old"][case])
        new = statistics.median(times["new"][case])
        ratios.append(new / old)
        print(f"| {case} | {old:.2f} | {new:.2f} | {new / old:.3f} |")
    if ratios:
        print(f"\n{len(ratios)} cases, new / old: min {min(ratios):.3f}, "
              f"median {statistics.median(ratios):.3f}, max {max(ratios):.3f}")


if __name__ == "__main__":
    main()
