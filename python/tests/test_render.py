"""render(): the same pixels as `volvis render`, the overrides by the command's flag
names, images as NumPy views, and the GIL released while a frame renders."""

import json
import threading
import time

import numpy
import pytest

import volvis

# (volvis render flags, the same as render() keyword arguments)
CASES = [
    ([], {}),
    (["--mode", "mip", "--size", "96"], {"mode": "mip", "size": 96}),
    (["--mode", "composite", "--interp", "cubic", "--azimuth", "30", "--elevation", "25",
      "--size", "80x64"],
     {"mode": "composite", "interp": "cubic", "azimuth": 30, "elevation": 25,
      "size": (80, 64)}),
    (["--mode", "iso", "--iso", "0.5", "--iso-color", "1,0.5,0.25", "--shading", "gooch",
      "--roll", "10", "--size", "72"],
     {"mode": "iso", "iso": 0.5, "iso_color": (1, 0.5, 0.25), "shading": "gooch",
      "roll": 10, "size": "72"}),
    (["--mode", "composite", "--tf", "grey", "--boundary", "--silhouette", "--jitter",
      "--step", "0.5", "--projection", "perspective", "--fov", "40", "--zoom", "1.5",
      "--early-termination", "0.9", "--size", "64", "--threads", "2"],
     {"mode": "composite", "tf": "grey", "boundary": True, "silhouette": True,
      "jitter": True, "step": 0.5, "projection": "perspective", "fov": 40, "zoom": 1.5,
      "early_termination": 0.9, "size": 64, "threads": 2}),
    (["--mode", "composite", "--no-preintegration", "--size", "56"],
     {"mode": "composite", "preintegration": False, "size": 56}),
    (["--mode", "slicer", "--size", "50"], {"mode": "slicer", "size": 50}),
    (["--mode", "composite", "--clip-plane", "1,0,0,20", "--clip-plane", "0,1,1,40",
      "--crop", "2,38,3,35,0,40", "--flat-cut-faces", "--size", "48"],
     {"mode": "composite", "clip_plane": [(1, 0, 0, 20), (0, 1, 1, 40)],
      "crop": (2, 38, 3, 35, 0, 40), "flat_cut_faces": True, "size": 48}),
    (["--mode", "mip", "--clip-plane", "0,-1,0,-10", "--size", "40"],
     {"mode": "mip", "clip_plane": "0,-1,0,-10", "size": 40}),
    (["--mode", "tf2d", "--interp", "nearest", "--size", "60"],
     {"mode": "tf2d", "interp": "nearest", "size": 60}),
    (["--mode", "pathtrace", "--samples", "3", "--seed", "11", "--anisotropy", "0.3",
      "--environment", "0.8", "--size", "40"],
     {"mode": "pathtrace", "samples": 3, "seed": "11", "anisotropy": 0.3,
      "environment": 0.8, "size": 40}),
]


@pytest.mark.parametrize("flags, overrides", CASES)
def test_same_pixels_as_the_command(cli_render, saved_png, flags, overrides):
    png, pixels = cli_render("builtin:marschner-lobb", *flags)
    image = volvis.render(volvis.builtin("marschner-lobb"), **overrides)
    numpy.testing.assert_array_equal(numpy.asarray(image), pixels)
    assert saved_png(image) == png


def test_a_scene_as_dict_path_or_scene_renders_alike(tmp_path, cli_render):
    scene = {"mode": "mip", "view": {"azimuth": 40, "elevation": -20},
             "image": {"width": 70, "height": 50, "background": [0.2, 0.1, 0, 1]}}
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    _, expected = cli_render("builtin:shepp-logan:64", "--scene", path, "--zoom", "1.2")
    volume = volvis.builtin("shepp-logan", 64)
    for given in (scene, path, str(path), volvis.Scene(scene), volvis.Scene.read(path)):
        image = volvis.render(volume, given, zoom=1.2)
        numpy.testing.assert_array_equal(numpy.asarray(image), expected)


def test_the_image_scene_is_the_dumped_scene(tmp_path):
    dump = tmp_path / "dump.json"
    __import__("conftest").run_volvis("render", "builtin:sphere:32", "--mode", "mip",
                                      "--tf", "ct-bone", "--dump-scene", dump, "-o",
                                      tmp_path / "x.png")
    image = volvis.render(volvis.builtin("sphere", 32), mode="mip", tf="ct-bone")
    assert image.scene.mip.use_transfer_function  # --tf turns it on
    assert image.scene.to_json() == json.loads(dump.read_text())
    assert image.scene == volvis.Scene.read(dump)


def test_a_transfer_function_file_or_object(tmp_path, cli_render):
    points = [{"value": 0.2, "color": [0, 0, 1, 0]}, {"value": 0.6, "color": [1, 0.5, 0, 0.4]},
              {"value": 1, "color": [1, 1, 1, 0.9]}]
    path = tmp_path / "tf.json"
    path.write_text(json.dumps(points))
    _, expected = cli_render("builtin:marschner-lobb", "--tf", path, "--size", "64")
    volume = volvis.builtin("marschner-lobb")
    for tf in (path, str(path), points, volvis.TransferFunction(points),
               volvis.TransferFunction.read(path)):
        image = volvis.render(volume, tf=tf, size=64)
        numpy.testing.assert_array_equal(numpy.asarray(image), expected)


def test_tf_auto_is_the_commands_boundary_function(cli_render):
    _, expected = cli_render("builtin:ct-like:48", "--tf", "auto", "--size", "48")
    image = volvis.render(volvis.builtin("ct-like", 48), tf="auto", size=48)
    numpy.testing.assert_array_equal(numpy.asarray(image), expected)


def test_false_flags_turn_settings_off():
    volume = volvis.builtin("marschner-lobb")
    on = {"shading": {"boundary": {"enabled": True}}, "image": {"width": 48, "height": 48}}
    plain = volvis.render(volume, size=48)
    off = volvis.render(volume, on, boundary=False)
    assert not off.scene.shading.boundary.enabled
    numpy.testing.assert_array_equal(numpy.asarray(off), numpy.asarray(plain))
    # Compositing pre-integrates by default; False turns it off.
    assert plain.scene.sampling.preintegration
    sampled = volvis.render(volume, size=48, preintegration=False)
    assert not sampled.scene.sampling.preintegration
    assert not numpy.array_equal(numpy.asarray(sampled), numpy.asarray(plain))


def test_arrays_and_paths_render_directly(cli_render):
    _, expected = cli_render("builtin:sphere:24", "--size", "40")
    array = numpy.array(numpy.asarray(volvis.builtin("sphere", 24)))
    for volume in (array, "builtin:sphere:24"):
        numpy.testing.assert_array_equal(numpy.asarray(volvis.render(volume, size=40)),
                                         expected)


def test_nan_voxels_render_as_the_command_renders_them(tmp_path, cli_render):
    array = numpy.asarray(volvis.builtin("marschner-lobb", 24)).copy()
    array[3:9, 4:12, 5:15] = numpy.nan
    array[10, 10, 10] = numpy.inf
    path = tmp_path / "nan.nrrd"
    volume = volvis.Volume(array)
    volvis.write(volume, path)
    _, expected = cli_render(path, "--size", "48", "--mode", "composite")
    image = volvis.render(volume, size=48, mode="composite")
    numpy.testing.assert_array_equal(numpy.asarray(image), expected)
    assert numpy.isnan(array[5, 5, 5])  # the array itself is left alone
    assert numpy.shares_memory(numpy.asarray(volume), array)


def test_the_image_is_a_uint8_view():
    image = volvis.render(volvis.builtin("sphere", 16), size=(30, 20))
    a, b = numpy.asarray(image), numpy.asarray(image)
    assert a.shape == (20, 30, 4) == image.shape and a.dtype == numpy.uint8
    assert numpy.shares_memory(a, b)
    assert (image.width, image.height) == (30, 20)
    assert image._repr_png_().startswith(b"\x89PNG\r\n\x1a\n")
    assert image.png() == image._repr_png_()
    assert image.stats["rays"] > 0 and image.stats["samples"] > 0
    assert image.stats["milliseconds"] >= 0


def test_frames_of_a_turning_camera_match_single_renders(cli_render):
    volume = volvis.builtin("shepp-logan", 48)
    for azimuth in (0, 90, 200):
        _, expected = cli_render("builtin:shepp-logan:48", "--azimuth", azimuth,
                                 "--size", "40", "--mode", "iso")
        image = volvis.render(volume, azimuth=azimuth, size=40, mode="iso")
        numpy.testing.assert_array_equal(numpy.asarray(image), expected)


@pytest.mark.parametrize("overrides, message", [
    ({"mode": "xray"}, "mode: unknown render mode 'xray' (known: slicer, mip, composite, iso, tf2d, pathtrace)"),
    ({"size": "12x"}, "--size: '12x' is not 2 numbers separated by 'x'"),
    ({"iso_color": (1, 0)}, "--iso-color: expected 3 numbers, got 2"),
    ({"elevation": 95}, "view.elevation: must be within [-90, 90]"),
    ({"tf": "no-such-preset.json"}, "no-such-preset.json: cannot open"),
    ({"threads": -1}, "--threads"),
    ({"azimut": 30}, "volvis.render: unknown option 'azimut'"),
    ({"mode": "mip", "iso": 3}, "--iso: not used by --mode mip"),
    ({"mode": "iso", "tf": "grey"}, "--tf: not used by --mode iso"),
])
def test_errors_are_the_commands_messages(tmp_path, overrides, message):
    with pytest.raises(volvis.Error) as error:
        volvis.render(volvis.builtin("sphere", 8), **overrides)
    assert str(error.value).startswith(message)
    assert "\n" not in str(error.value)
    assert isinstance(error.value, ValueError)


def test_cli_and_python_errors_agree(tmp_path):
    result = __import__("conftest").run_volvis(
        "render", "builtin:sphere:8", "--elevation", "95", "-o", tmp_path / "x.png",
        check=False)
    with pytest.raises(volvis.Error) as error:
        volvis.render(volvis.builtin("sphere", 8), elevation=95)
    assert result.stderr.strip() == f"volvis: {error.value}"


def test_the_gil_is_released_while_rendering():
    volume = volvis.builtin("shepp-logan", 96)
    volvis.render(volume, size=32)  # the volume's derived data, outside the timing
    done = threading.Event()
    ticks = [0]

    def count():
        while not done.is_set():
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        before = ticks[0]
        time.sleep(0.2)  # sleeping releases the GIL: the counter's rate alone
        rate = (ticks[0] - before) / 0.2
        # Frames for at least 0.2 s. Held through each call, the GIL would let the
        # counter run for a switch interval (5 ms) per frame at most; released, the
        # counter runs all along.
        before = ticks[0]
        start = time.perf_counter()
        frames = 0
        while frames == 0 or time.perf_counter() - start < 0.2:
            volvis.render(volume, size=512, mode="composite", interp="cubic", threads=1)
            frames += 1
        seconds = time.perf_counter() - start
        during = ticks[0] - before
    finally:
        done.set()
        counter.join()
    assert during > 0.25 * rate * seconds, (during, rate, seconds, frames)


def test_threads_render_one_volume_in_turn():
    volume = volvis.builtin("marschner-lobb", 32)
    expected = numpy.asarray(volvis.render(volume, size=48, azimuth=10)).copy()
    results = []

    def work():
        results.append(numpy.asarray(volvis.render(volume, size=48, azimuth=10)).copy())

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 4
    for r in results:
        numpy.testing.assert_array_equal(r, expected)


def test_ctrl_c_cancels_a_frame(tmp_path):
    import subprocess
    import sys

    script = tmp_path / "interrupt.py"
    script.write_text(
        "import os, signal, threading, time, volvis\n"
        "volume = volvis.builtin('shepp-logan', 64)\n"
        "volvis.render(volume, size=16)\n"
        "threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT)).start()\n"
        "start = time.perf_counter()\n"
        "try:\n"
        "    volvis.render(volume, size=4096, interp='cubic', threads=1, step=0.25)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print(f'interrupted after {time.perf_counter() - start:.1f} s')\n"
        "image = volvis.render(volume, size=32)\n"  # the volume renders on
        "print(image.shape)\n")
    result = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].startswith("interrupted after"), result.stdout
    assert float(lines[0].split()[2]) < 10
    assert lines[1] == "(32, 32, 4)"
