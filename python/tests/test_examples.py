"""The scripts of examples/python run and write what they say."""

import os
import subprocess
import sys

import numpy
import pytest

from conftest import REPO, read_png

EXAMPLES = REPO / "examples" / "python"


def run(script, *args):
    result = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)],
                            capture_output=True, text=True, env=dict(os.environ))
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_dicom_series(tmp_path):
    out = tmp_path / "side-by-side.png"
    stdout = run("dicom_series.py", "-o", out, "--size", "96")
    assert "HU" in stdout
    pixels = read_png(out)
    assert pixels.shape == (96, 192, 4)
    left, right = pixels[:, :96], pixels[:, 96:]
    assert left.any() and right.any() and not numpy.array_equal(left, right)


def test_dicom_series_of_a_given_folder(tmp_path):
    sys.path.insert(0, str(EXAMPLES))
    import dicom_series

    hu = numpy.full((6, 20, 24), -1000, numpy.int16)
    hu[2:4, 5:15, 6:18] = 700
    dicom_series.write_series(tmp_path / "series", hu, (1, 1, 2))
    run("dicom_series.py", tmp_path / "series", "-o", tmp_path / "x.png", "--size", "32")
    assert read_png(tmp_path / "x.png").shape == (32, 64, 4)


def test_turntable(tmp_path):
    out = tmp_path / "turn.gif"
    run("turntable.py", "builtin:marschner-lobb:24", "-o", out, "--frames", "6",
        "--size", "40")
    from PIL import Image

    with Image.open(out) as gif:
        assert gif.n_frames == 6 and gif.size == (40, 40)


def test_numpy_volume(tmp_path):
    run("numpy_volume.py", "-o", tmp_path)
    for mode in ("slicer", "mip", "composite", "iso", "tf2d"):
        assert read_png(tmp_path / f"gyroid-{mode}.png").shape == (160, 160, 4)
    # The command renders the saved scene on the saved volume to the same pixels.
    from conftest import run_volvis

    run_volvis("render", tmp_path / "gyroid.nrrd", "--scene", tmp_path / "gyroid-scene.json",
               "-o", tmp_path / "cli.png")
    numpy.testing.assert_array_equal(read_png(tmp_path / "cli.png"),
                                     read_png(tmp_path / "gyroid-tf2d.png"))


@pytest.mark.parametrize("script", sorted(p.name for p in EXAMPLES.glob("*.py")))
def test_every_example_has_a_test(script):
    assert f'"{script}"' in (REPO / "python" / "tests" / "test_examples.py").read_text()
