"""VolVis, a direct volume renderer for the CPU, from Python.

    import numpy, volvis
    volume = volvis.read("walnut.dat")                # any format `volvis` reads
    volume = volvis.Volume(array, spacing=(1, 1, 2))  # a NumPy array [z, y, x], not copied
    image = volvis.render(volume, mode="mip", size=256, azimuth=30)
    pixels = numpy.asarray(image)                     # (256, 256, 4) uint8, not copied

render() takes a scene (a dict in the scene-file form, a path, or a volvis.Scene) and the
overrides of `volvis render` by the names of its flags; it renders the same pixels as the
command. Every error is a volvis.Error (a ValueError) with the command's one-line message.
See docs/python.md.
"""

import os as _os

from ._volvis import (  # noqa: F401
    Error,
    Image,
    Scene,
    TransferFunction,
    TransferFunction2D,
    Volume,
    builtin,
    read,
    write,
)
from . import _volvis

__all__ = [
    "Error",
    "Image",
    "Scene",
    "TransferFunction",
    "TransferFunction2D",
    "Volume",
    "builtin",
    "read",
    "render",
    "write",
]


def render(volume, scene=None, **overrides):
    """Renders `volume` and returns a volvis.Image.

    volume: a volvis.Volume, a NumPy array [z, y, x] (wrapped with spacing 1, 1, 1), or a
    path or "builtin:NAME[:N]" to read. scene: None (the defaults), a dict in the
    scene-file form, a scene file's path, or a volvis.Scene. The overrides are those of
    `volvis render`, by the names of its flags with dashes as underscores, applied over
    the scene: mode, interp, size (N, (W, H) or "WxH"), azimuth, elevation, roll, zoom,
    projection, fov, step, jitter, early_termination, iso, iso_color ((r, g, b)), tf (a
    preset name, a JSON file, a volvis.TransferFunction or its points), shading,
    boundary, silhouette, threads (0: every core). jitter, boundary and silhouette set
    to False turn the setting off. The GIL is released while the frame renders; the
    volume keeps what the renderer derives from it for the next frame.
    """
    if not isinstance(volume, Volume):
        if isinstance(volume, (str, bytes, _os.PathLike)):
            volume = read(volume)
        else:
            volume = Volume(volume)
    return _volvis._render(volume, scene, **overrides)


class _Section:
    """A section of a Scene's JSON form (scene.view, scene.shading.phong, ...), read and
    written as attributes; each assignment goes through Scene.update and its checks."""

    __slots__ = ("_scene", "_path")

    def __init__(self, scene, path):
        object.__setattr__(self, "_scene", scene)
        object.__setattr__(self, "_path", path)

    def _json(self):
        j = self._scene.to_json()
        for key in self._path:
            j = j[key]
        return j

    def __getattr__(self, name):
        j = self._json()
        if name not in j:
            raise AttributeError(f"scene section {'.'.join(self._path)} has no key {name!r}")
        return _wrap(self._scene, self._path + (name,), j[name])

    def __setattr__(self, name, value):
        patch = {name: value}
        for key in reversed(self._path):
            patch = {key: patch}
        self._scene.update(patch)

    def __dir__(self):
        return list(self._json())

    def to_json(self):
        return self._json()

    def __eq__(self, other):
        if isinstance(other, _Section):
            other = other.to_json()
        return self._json() == other

    def __repr__(self):
        return f"{'.'.join(self._path)}: {self._json()!r}"


def _wrap(scene, path, value):
    return _Section(scene, path) if isinstance(value, dict) else value


def _scene_getattr(self, name):
    if name.startswith("__"):
        raise AttributeError(name)
    j = self.to_json()
    if name not in j:
        raise AttributeError(f"volvis.Scene has no key {name!r}")
    return _wrap(self, (name,), j[name])


def _scene_setattr(self, name, value):
    if hasattr(type(self), name):  # a method or a property of the class
        object.__setattr__(self, name, value)
    else:
        self.update({name: value})


def _scene_dir(self):
    return sorted(set(object.__dir__(self)) | set(self.to_json()))


Scene.__getattr__ = _scene_getattr
Scene.__setattr__ = _scene_setattr
Scene.__dir__ = _scene_dir

for _name in __all__:
    _object = globals()[_name]
    if getattr(_object, "__module__", None) == "volvis._volvis":
        try:
            _object.__module__ = "volvis"
        except (AttributeError, TypeError):
            pass
del _name, _object
