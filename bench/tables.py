#!/usr/bin/env python3
"""Turns the raw output of bench/measure-all.sh into the Markdown tables of
docs/performance.md: medians over the rounds, and the ratios between them.

Usage: bench/tables.py [OUT]   (default bench-out/)
"""
import re
import statistics
import sys
from collections import defaultdict
from pathlib import Path


def bench_lines(path):
    """Yields (block title, case, ms, Msamples/s) from `volvis bench` output with
    '== TITLE' lines between blocks."""
    title = ""
    for line in Path(path).read_text().splitlines():
        if line.startswith("== "):
            title = line[3:].strip()
            continue
        m = re.match(r"(\S+)\s+([\d.]+) ms\s+[\d.]+ Mrays/s\s+([\d.]+) Msamples/s", line)
        if m:
            yield title, m.group(1), float(m.group(2)), float(m.group(3))


def medians(path):
    runs = defaultdict(list)
    for title, case, ms, _ in bench_lines(path):
        runs[(title, case)].append(ms)
    return {key: statistics.median(v) for key, v in runs.items()}


def cases(table):
    seen = []
    for _, case in table:
        if case not in seen:
            seen.append(case)
    return seen


def main():
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "bench-out")
    print((out / "machine.txt").read_text())

    text = (out / "vtk.txt").read_text()
    print("### VTK against volvis, the grid of views\n")
    print("```\n" + text[text.index("VTK / volvis, ratio"):].strip() + "\n```\n")

    suite = medians(out / "suite.txt")
    has_baseline = any(title == "baseline" for title, _ in suite)
    print("### Suite (median ms)\n")
    print("| case | " + ("baseline | " if has_baseline else "") + "volvis | " +
          ("speed-up |" if has_baseline else ""))
    print("|---|" + ("---|---|---|" if has_baseline else "---|"))
    for case in cases(suite):
        new = suite[("volvis", case)]
        if has_baseline:
            old = suite[("baseline", case)]
            print(f"| {case} | {old:.1f} | {new:.1f} | {old / new:.2f}x |")
        else:
            print(f"| {case} | {new:.1f} |")
    print()
    print("### Tri-cubic against tri-linear, isosurface against compositing\n")
    for case in cases(suite):
        if "/cubic/" in case:
            linear = case.replace("/cubic/", "/linear/")
            print(f"- {case}: {suite[('volvis', case)] / suite[('volvis', linear)]:.2f}x")
    for case in cases(suite):
        if "/iso/linear/" in case:
            composite = case.replace("/iso/", "/composite/")
            print(f"- {case} {suite[('volvis', case)]:.1f} ms against "
                  f"{composite} {suite[('volvis', composite)]:.1f} ms")
    print()

    threads = medians(out / "threads.txt")
    print("### 1 against 2 threads (median ms)\n")
    print("| case | 1 thread | 2 threads | speed-up |\n|---|---|---|---|")
    for case in cases(threads):
        if case.endswith("/threads-1"):
            base = case[: -len("/threads-1")]
            one, two = threads[("", case)], threads[("", base + "/threads-2")]
            print(f"| {base} | {one:.1f} | {two:.1f} | {one / two:.2f}x |")
    print()

    runs = defaultdict(list)
    for _, case, ms, rate in bench_lines(out / "scaling.txt"):
        runs[case].append((ms, rate))
    print("### Cost against image and volume size (median ms, Msamples/s)\n")
    print("| case | ms | Msamples/s |\n|---|---|---|")
    for case, values in runs.items():
        ms = statistics.median(v[0] for v in values)
        rate = statistics.median(v[1] for v in values)
        print(f"| {case} | {ms:.1f} | {rate:.0f} |")


if __name__ == "__main__":
    main()
