#!/usr/bin/env python3
"""What rendering through Python costs over `volvis bench`, and what wrapping a NumPy
array costs.

    /usr/bin/python3 bench/python_overhead.py [--volvis build/volvis] [--rounds 5]
        [--frames 15] [--pairs 41] [--threads 0] [--json out.json]

1. Overhead per frame, for each scene (512^2 images of the CT-like 256^3 volume, as in
   the `volvis bench` suite), measured two ways:
   a. In turns with `volvis bench --volume builtin:ct-like:256 --scene FILE`, which
      renders two untimed frames and then --frames timed ones and reports their median;
      Python does the same with volvis.render(volume, scene) (the same two warm-up
      frames, then timed calls, each through numpy.asarray of its image, so the time
      holds the keyword and scene handling, the GIL release, the conversion to 8-bit
      RGBA and the view). The two alternate for --rounds rounds (A B B A ...); the figure
      is the median over rounds of each round's median.
   b. In pairs within this process, on one volume: a frame timed as `volvis bench` times
      it (volvis._volvis._bench_frame: the resolved scene through the volume's
      FrameCache, the render call alone) and a frame through volvis.render as above,
      --pairs times, the order alternating; the figure is the median of the pairs'
      differences. Both frames of a pair see the same machine, so this isolates what
      Python adds from the changes of machine speed that (a) also measures, which on a
      shared machine are larger than the overhead.
   c. Within each Python frame of (b): its time less the renderer's own time for the
      same call (image.stats["milliseconds"], what FrameCache::render measures, as
      `volvis bench` does): what the Python call costs around the very render that
      `volvis bench` times, free of the frame-to-frame noise of (a) and (b).
   The check: (c)'s median is at most 2% of the frame or 1 ms, whichever is more; (a)
   and (b) show that the renders themselves run alike. With PYTHONPATH unset the module
   is taken from build/python.

2. Wrapping. A 512^3 uint16 and a 512^3 float32 array are wrapped by volvis.Volume and,
   for comparison, copied with numpy: the time of each, the process's resident memory
   before and after (VmRSS from /proc/self/status), and whether numpy.asarray(volume)
   shares the array's memory. The value range, which the first frame needs, is timed
   apart: one read of the voxels, no copy.
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parent.parent
if "PYTHONPATH" not in os.environ:
    sys.path.insert(0, str(REPO / "build" / "python"))

import numpy  # noqa: E402

import volvis  # noqa: E402
from volvis import _volvis  # noqa: E402

VOLUME = "builtin:ct-like:256"

# The `volvis bench` suite's settings for ct-like-256 (apps/volvis/bench_command.cpp):
# elevation 20, ct_transfer_function(50, 150, 255) (src/volvis/transfer/), iso value 150.
CT_TF = volvis.TransferFunction(
    [(0.0, (0.0, 0.0, 0.0, 0.0)), (50.0, (0.9, 0.6, 0.5, 0.0)),
     (50.0 * 1.3, (0.9, 0.6, 0.5, 0.02)), (150.0, (0.95, 0.85, 0.75, 0.05)),
     (150.0 * 1.2, (1.0, 0.95, 0.85, 0.6)), (255.0, (1.0, 1.0, 1.0, 0.9))])


def scenes():
    base = {"view": {"elevation": 20}, "image": {"width": 512, "height": 512},
            "transfer_function": CT_TF.to_json(), "iso": {"value": 150}}
    out = {}
    for name, patch in [("mip", {"mode": "mip"}),
                        ("composite", {"mode": "composite", "shading": {"model": "none"},
                                       "sampling": {"preintegration": False}}),
                        ("composite-phong", {"mode": "composite",
                                             "shading": {"model": "phong"},
                                             "sampling": {"preintegration": False}}),
                        ("iso", {"mode": "iso"})]:
        scene = volvis.Scene(base)
        scene.update(patch)
        out[name] = scene
    return out


def cli_median(volvis_binary, scene_file, frames, threads, scratch):
    out = pathlib.Path(scratch) / "bench.json"
    subprocess.run([volvis_binary, "bench", "--volume", VOLUME, "--scene", str(scene_file),
                    "--frames", str(frames), "--threads", str(threads), "--json", str(out)],
                   check=True, stdout=subprocess.DEVNULL)
    return json.loads(out.read_text())["results"][0]["median_ms"]


def python_median(volume, scene, frames, threads):
    for _ in range(2):  # as volvis bench: derived data, then cell codes and warm pages
        numpy.asarray(volvis.render(volume, scene, threads=threads))
    times = []
    for _ in range(frames):
        start = time.perf_counter()
        numpy.asarray(volvis.render(volume, scene, threads=threads))
        times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)


def paired(scene, pairs, threads):
    """(median volvis-bench-style frame, median Python frame, median difference), ms."""
    volume = volvis.read(VOLUME)
    resolved = scene.resolve(volume)
    for _ in range(2):
        _volvis._bench_frame(volume, resolved, threads)
        numpy.asarray(volvis.render(volume, scene, threads=threads))
    bench, py, differences, around = [], [], [], []
    for i in range(pairs):
        times = {}
        for which in (("bench", "py") if i % 2 == 0 else ("py", "bench")):
            if which == "bench":
                times[which] = _volvis._bench_frame(volume, resolved, threads)
            else:
                start = time.perf_counter()
                image = volvis.render(volume, scene, threads=threads)
                numpy.asarray(image)
                times[which] = (time.perf_counter() - start) * 1e3
                around.append(times[which] - image.stats["milliseconds"])
        bench.append(times["bench"])
        py.append(times["py"])
        differences.append(times["py"] - times["bench"])
    median = statistics.median
    return median(bench), median(py), median(differences), median(around)


def overhead(args):
    print(f"{VOLUME}, 512^2, {args.threads or os.cpu_count()} threads", flush=True)
    results = []
    with tempfile.TemporaryDirectory() as scratch:
        for name, scene in scenes().items():
            scene_file = pathlib.Path(scratch) / f"{name}.json"
            scene.write(scene_file)
            cli, py = [], []
            for r in range(args.rounds):
                order = ("cli", "py") if r % 2 == 0 else ("py", "cli")
                for which in order:
                    if which == "cli":
                        cli.append(cli_median(args.volvis, scene_file, args.frames,
                                              args.threads, scratch))
                    else:
                        # A fresh volume each round, as each `volvis bench` run has.
                        py.append(python_median(volvis.read(VOLUME), scene, args.frames,
                                                args.threads))
            c, p = statistics.median(cli), statistics.median(py)
            pb, pp, pd, pa = paired(scene, args.pairs, args.threads)
            allowed = max(0.02 * pb, 1.0)
            result = {"scene": name, "volvis_bench_ms": c, "python_ms": p,
                      "rounds_volvis_bench_ms": cli, "rounds_python_ms": py,
                      "paired_bench_frame_ms": pb, "paired_python_ms": pp,
                      "paired_difference_ms": pd, "around_render_ms": pa,
                      "allowed_ms": allowed, "ok": pa <= allowed}
            results.append(result)
            print(f"{name:16} (a) volvis bench {c:6.2f} ms, python {p:6.2f} ms ({p - c:+5.2f})  "
                  f"(b) {pb:6.2f} ms, {pp:6.2f} ms ({pd:+5.2f})  (c) python adds "
                  f"{pa:4.2f} ms ({100 * pa / pb:3.1f}%): "
                  f"{'ok' if result['ok'] else 'OVER'} (allowed {allowed:.2f} ms)",
                  flush=True)
    return results


def rss_mib():
    for line in pathlib.Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def wrapping():
    results = []
    for dtype in ("uint16", "float32"):
        array = numpy.ones((512, 512, 512), dtype)  # every page written
        array[::7, ::5, ::3] = 9
        before = rss_mib()
        start = time.perf_counter()
        volume = volvis.Volume(array, spacing=(1, 1, 1))
        wrap_ms = (time.perf_counter() - start) * 1e3
        after = rss_mib()
        shares = bool(numpy.shares_memory(numpy.asarray(volume), array))
        start = time.perf_counter()
        value_range = volume.range
        range_ms = (time.perf_counter() - start) * 1e3
        after_range = rss_mib()
        start = time.perf_counter()
        copy = array.copy()
        copy_ms = (time.perf_counter() - start) * 1e3
        after_copy = rss_mib()
        del copy
        result = {"dtype": dtype, "array_mib": array.nbytes / 2**20, "wrap_ms": wrap_ms,
                  "wrap_rss_mib": after - before, "shares_memory": shares,
                  "range_ms": range_ms, "range_rss_mib": after_range - after,
                  "range": value_range, "numpy_copy_ms": copy_ms,
                  "numpy_copy_rss_mib": after_copy - after_range}
        results.append(result)
        print(f"512^3 {dtype:8} ({result['array_mib']:.0f} MiB): wrap {wrap_ms:.3f} ms, "
              f"+{after - before:.1f} MiB, shares memory: {shares}; range {range_ms:.0f} ms, "
              f"+{after_range - after:.1f} MiB; numpy copy {copy_ms:.0f} ms, "
              f"+{after_copy - after_range:.0f} MiB", flush=True)
        del volume, array
    return results


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--volvis", default=str(REPO / "build" / "volvis"))
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--frames", type=int, default=15)
    parser.add_argument("--pairs", type=int, default=41)
    parser.add_argument("--threads", type=int, default=0, help="0: every core")
    parser.add_argument("--json", help="write the results to this file")
    parser.add_argument("--skip-overhead", action="store_true")
    parser.add_argument("--skip-wrapping", action="store_true")
    args = parser.parse_args()
    report = {"threads": args.threads or os.cpu_count(), "frames": args.frames,
              "rounds": args.rounds, "pairs": args.pairs}
    if not args.skip_overhead:
        report["overhead"] = overhead(args)
    if not args.skip_wrapping:
        report["wrapping"] = wrapping()
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(report, indent=2) + "\n")
    ok = all(r["ok"] for r in report.get("overhead", [])) and \
        all(r["shares_memory"] and r["wrap_rss_mib"] < 1 for r in report.get("wrapping", []))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
