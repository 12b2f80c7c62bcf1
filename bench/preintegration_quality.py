#!/usr/bin/env python3
"""What pre-integrated compositing buys and costs: the thin shells of opacity of
src/volvis/render/preintegrated_compositing_test.cpp on the nucleon and the CT head,
rendered at a step of one voxel with and without pre-integration (and jitter), against
a step of 0.1 without: the PSNR of the 8-bit colours, and the median milliseconds of
five frames (volvis.render(), every core).

    PYTHONPATH=build/python /usr/bin/python3 bench/preintegration_quality.py [DATASETS]

DATASETS defaults to $VOLVIS_DATASETS, else /work/shared/datasets.
"""
import math
import os
import pathlib
import statistics
import sys
import time

import numpy

import volvis

DATASETS = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else
                        os.environ.get("VOLVIS_DATASETS", "/work/shared/datasets"))


def thin_shell(centre, half_width, color, opacity):
    """As thin_shell() in preintegrated_compositing_test.cpp."""
    clear, shell = [*color, 0.0], [*color, opacity]
    return [{"value": v, "color": c}
            for v, c in [(centre - 10 * half_width, clear), (centre - half_width, clear),
                         (centre, shell), (centre + half_width, clear),
                         (centre + 10 * half_width, clear)]]


CASES = {
    "nucleon": (lambda: volvis.read(DATASETS / "voreen" / "nucleon.dat"),
                dict(size=160, azimuth=30, elevation=20,
                     tf=thin_shell(125, 5, (1, 0.8, 0.3), 0.9))),
    "CT head": (lambda: volvis.read(DATASETS / "CThead" / "CThead", slice_stack=True,
                                    raw_dims=(256, 256), raw_type="int16",
                                    byte_order="big", spacing=(1, 1, 2)),
                dict(size=192, roll=180, azimuth=40,
                     tf=thin_shell(1200, 50, (1, 0.9, 0.8), 0.8))),
}


def psnr(a, b):
    a = numpy.asarray(a)[..., :3].astype(float)
    b = numpy.asarray(b)[..., :3].astype(float)
    mse = numpy.mean((a - b) ** 2)
    return math.inf if mse == 0 else 10 * math.log10(255 ** 2 / mse)


def main():
    print("| volume | step | pre-integrated | jitter | PSNR dB | ms |")
    print("|---|---|---|---|---|---|")
    for name, (read, scene) in CASES.items():
        volume = read()
        reference = volvis.render(volume, step=0.1, preintegration=False, **scene)
        for step, preintegration, jitter in [(0.1, False, False), (1, False, False),
                                             (1, False, True), (1, True, False),
                                             (1, True, True)]:
            flags = dict(step=step, preintegration=preintegration, jitter=jitter, **scene)
            image = volvis.render(volume, **flags)
            times = []
            for _ in range(5):
                start = time.perf_counter()
                volvis.render(volume, **flags)
                times.append(1000 * (time.perf_counter() - start))
            ms = statistics.median(times)
            quality = "reference" if step == 0.1 else f"{psnr(image, reference):.1f}"
            print(f"| {name} | {step} | {'yes' if preintegration else 'no'} | "
                  f"{'yes' if jitter else 'no'} | {quality} | {ms:.1f} |")


if __name__ == "__main__":
    main()
