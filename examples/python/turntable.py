#!/usr/bin/env python3
"""A turntable: the camera orbits a volume in N frames, written as an animated GIF
(imageio if it is installed, else Pillow).

    python3 examples/python/turntable.py [VOLUME] [-o turntable.gif] [--frames 36]

VOLUME is any file `volvis` reads or builtin:NAME[:N] (default: the Marschner-Lobb
volume as an isosurface). Every frame after the first reuses what the renderer derived
from the volume.
"""

import argparse

import numpy

import volvis


def turntable(volume, frames, **scene):
    """The frames of one turn about the volume's z axis, as (H, W, 4) uint8 arrays."""
    return [numpy.asarray(volvis.render(volume, azimuth=360 * i / frames, **scene))
            for i in range(frames)]


def write_gif(path, frames, fps):
    rgb = [f[:, :, :3] for f in frames]
    try:
        import imageio

        imageio.mimsave(path, rgb, duration=1 / fps)
    except ImportError:
        from PIL import Image

        images = [Image.fromarray(f) for f in rgb]
        images[0].save(path, save_all=True, append_images=images[1:], loop=0,
                       duration=int(1000 / fps))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("volume", nargs="?", default="builtin:marschner-lobb")
    parser.add_argument("-o", "--output", default="turntable.gif")
    parser.add_argument("--frames", type=int, default=36)
    parser.add_argument("--size", type=int, default=192)
    parser.add_argument("--mode", default="iso")
    args = parser.parse_args()

    volume = volvis.read(args.volume)
    frames = turntable(volume, args.frames, mode=args.mode, elevation=20, size=args.size)
    write_gif(args.output, frames, fps=12)
    print(f"wrote {args.output}: {len(frames)} frames of {frames[0].shape[1]}x"
          f"{frames[0].shape[0]}")


if __name__ == "__main__":
    main()
