#!/usr/bin/env python3
"""A volume computed with NumPy, wrapped without a copy and rendered in every mode; the
scene is a volvis.Scene changed through its attributes and saved as a scene file that
`volvis render --scene` renders alike.

    python3 examples/python/numpy_volume.py [-o OUTPUT_FOLDER]
"""

import argparse
import pathlib

import numpy

import volvis


def gyroid(n=96):
    """sin x cos y + sin y cos z + sin z cos x over two periods, [z, y, x], float32."""
    t = numpy.linspace(0, 4 * numpy.pi, n, dtype=numpy.float32)
    z, y, x = numpy.meshgrid(t, t, t, indexing="ij")
    return numpy.sin(x) * numpy.cos(y) + numpy.sin(y) * numpy.cos(z) + \
        numpy.sin(z) * numpy.cos(x)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default=".")
    args = parser.parse_args()
    out = pathlib.Path(args.output)
    out.mkdir(parents=True, exist_ok=True)

    array = gyroid()
    volume = volvis.Volume(array)
    assert numpy.shares_memory(numpy.asarray(volume), array)

    scene = volvis.Scene({"view": {"azimuth": 30, "elevation": 25}})
    scene.image = {"width": 160, "height": 160}  # both at once: 0 x 0 is automatic
    scene.iso.value = 0.0
    scene.iso.color = (0.3, 0.6, 0.9)
    scene.transfer_function = volvis.TransferFunction(
        [(-1.5, (0, 0, 0, 0)), (0.0, (0.2, 0.5, 1.0, 0.3)), (1.5, (1, 1, 1, 0))])
    for mode in ("slicer", "mip", "composite", "iso", "tf2d"):
        scene.mode = mode
        image = volvis.render(volume, scene)
        image.save(out / f"gyroid-{mode}.png")
        print(f"{mode:9} {image.stats['milliseconds']:6.1f} ms")
    scene.write(out / "gyroid-scene.json")
    volvis.write(volume, out / "gyroid.nrrd")
    print(f"wrote {out}/gyroid-*.png; volvis render {out}/gyroid.nrrd --scene "
          f"{out}/gyroid-scene.json renders the last one")


if __name__ == "__main__":
    main()
