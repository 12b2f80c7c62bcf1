"""Volumes: wrapping NumPy arrays without copies, the view back, reading and writing."""

import gc
import sys

import numpy
import pytest

import volvis


@pytest.mark.parametrize("dtype", ["uint8", "int16", "uint16", "float32"])
def test_c_contiguous_arrays_are_wrapped_without_a_copy(dtype):
    array = numpy.arange(4 * 5 * 6).astype(dtype).reshape(4, 5, 6)
    volume = volvis.Volume(array, spacing=(0.5, 1, 2))
    view = numpy.asarray(volume)
    assert numpy.shares_memory(view, array)
    assert volume.base is array
    assert view.shape == volume.shape == (4, 5, 6)
    assert volume.dims == (6, 5, 4)
    assert volume.spacing == (0.5, 1.0, 2.0)
    assert volume.dtype == numpy.dtype(dtype)
    assert volume.nbytes == array.nbytes
    assert volume.range == (0.0, float(array.max()))
    assert view.dtype == numpy.dtype(dtype)
    numpy.testing.assert_array_equal(view, array)


def test_the_view_is_read_only_and_keeps_the_volume_alive():
    volume = volvis.builtin("sphere", 8)
    view = numpy.asarray(volume)
    assert not view.flags.writeable
    with pytest.raises(ValueError):
        view[0, 0, 0] = 1
    expected = view.copy()
    del volume
    gc.collect()
    numpy.testing.assert_array_equal(view, expected)


def test_the_volume_keeps_the_array_alive():
    array = numpy.full((3, 4, 5), 7, numpy.uint16)
    references = sys.getrefcount(array)
    volume = volvis.Volume(array)
    assert sys.getrefcount(array) > references
    del array
    gc.collect()
    assert numpy.asarray(volume).sum() == 7 * 60
    assert volume.base.shape == (3, 4, 5)


def test_other_layouts_are_copied_once_into_c_order():
    base = numpy.arange(6 * 5 * 4, dtype=numpy.float32).reshape(6, 5, 4)
    for array in (base[:, :, ::2], base.transpose(2, 1, 0), numpy.asfortranarray(base),
                  base.astype(">f4")):
        volume = volvis.Volume(array)
        view = numpy.asarray(volume)
        assert not numpy.shares_memory(view, base)
        assert view.flags.c_contiguous and view.dtype == numpy.float32
        numpy.testing.assert_array_equal(view, array)
        assert volume.base is not None and volume.base.flags.owndata


def test_copy_and_dtype_convert():
    array = numpy.ones((2, 3, 4), numpy.uint8)
    copied = volvis.Volume(array, copy=True)
    assert not numpy.shares_memory(numpy.asarray(copied), array)
    converted = volvis.Volume(numpy.ones((2, 3, 4), numpy.float64) / 3, dtype="float32")
    assert converted.dtype == numpy.float32
    assert numpy.asarray(converted)[0, 0, 0] == numpy.float32(1 / 3)


def test_read_only_arrays_are_wrapped():
    array = numpy.arange(60, dtype=numpy.uint8).reshape(3, 4, 5)
    array.flags.writeable = False
    volume = volvis.Volume(array)
    assert numpy.shares_memory(numpy.asarray(volume), array)


@pytest.mark.parametrize("array, message", [
    (numpy.zeros((4, 4), numpy.uint8), "expected a 3D array indexed [z, y, x], got 2"),
    (numpy.zeros((2, 2, 2), numpy.float64), "dtype float64 is not a voxel type"),
    (numpy.zeros((2, 2, 2), numpy.int32), "dtype int32 is not a voxel type"),
    (numpy.zeros((0, 2, 2), numpy.uint8), "must all be positive"),
])
def test_unusable_arrays_raise_volvis_error(array, message):
    with pytest.raises(volvis.Error, match=message.replace("[", r"\[").replace("]", r"\]")):
        volvis.Volume(array)


def test_bad_spacing_is_an_error_with_the_librarys_message():
    with pytest.raises(volvis.Error) as error:
        volvis.Volume(numpy.zeros((2, 2, 2), numpy.uint8), spacing=(1, 0, 1))
    assert str(error.value) == "volume: spacing 1 0 1 must be finite and positive"
    assert isinstance(error.value, ValueError)


def test_range_ignores_nan_and_is_computed_once_needed():
    array = numpy.zeros((2, 2, 2), numpy.float32)
    array[0, 0, 0] = numpy.nan
    array[1, 1, 1] = 5
    array[0, 1, 0] = -numpy.inf
    assert volvis.Volume(array).range == (0.0, 5.0)


def test_builtin_is_the_commands_builtin():
    ml = volvis.builtin("marschner-lobb", 41)
    assert ml.shape == (41, 41, 41) and ml.dtype == numpy.float32
    same = volvis.read("builtin:marschner-lobb:41")
    numpy.testing.assert_array_equal(numpy.asarray(ml), numpy.asarray(same))
    assert volvis.builtin("sphere").shape == (64, 64, 64)
    with pytest.raises(volvis.Error, match="unknown"):
        volvis.builtin("teapot")


@pytest.mark.parametrize("extension", [".fld", ".nrrd", ".mha"])
def test_write_and_read_back(tmp_path, extension):
    array = (numpy.arange(5 * 6 * 7) % 251).astype(numpy.int16).reshape(5, 6, 7)
    path = tmp_path / ("v" + extension)
    volvis.write(volvis.Volume(array, spacing=(1, 2, 3)), path)
    back = volvis.read(path)
    numpy.testing.assert_array_equal(numpy.asarray(back), array)
    assert back.spacing == (1.0, 2.0, 3.0)


def test_read_raw_with_the_commands_options(tmp_path):
    array = numpy.arange(4 * 3 * 2, dtype=">u2").reshape(2, 3, 4)
    path = tmp_path / "v.raw"
    array.tofile(path)
    volume = volvis.read(path, raw_dims=(4, 3, 2), raw_type="uint16", byte_order="big",
                         spacing=(1, 1, 2))
    numpy.testing.assert_array_equal(numpy.asarray(volume), array)
    assert volume.spacing == (1.0, 1.0, 2.0)
    same = volvis.read(str(path), raw_dims="4x3x2", raw_type=numpy.uint16,
                       byte_order="big")
    numpy.testing.assert_array_equal(numpy.asarray(same), array)


@pytest.mark.parametrize("options, message", [
    ({"raw_type": "uint8"}, "--raw-type: needs --raw-dims (it describes headerless data)"),
    ({"raw_dims": "4x4x4"}, "--raw-dims: needs --raw-type as well"),
    ({"raw_dims": "4x0x4", "raw_type": "uint8"}, "--raw-dims: '4x0x4' has '0'"),
    ({"max_memory": "8X"}, "--max-memory: '8X' is not a positive size"),
    ({"raw_dims": (4, 4, 4), "raw_type": "complex64"},
     "--raw-type: unknown voxel type 'complex64'"),
    ({"colour": "red"}, "volvis.read: unknown option 'colour'"),
])
def test_read_errors_are_the_commands(tmp_path, options, message):
    with pytest.raises(volvis.Error) as error:
        volvis.read(tmp_path / "missing.raw", **options)
    assert str(error.value).startswith(message)
    assert "\n" not in str(error.value)


def test_read_errors_name_the_file(tmp_path):
    path = tmp_path / "notes.txt"
    path.write_text("not a volume\n")
    with pytest.raises(volvis.Error) as error:
        volvis.read(path)
    assert str(error.value).startswith(str(path))
    cli = __import__("conftest").run_volvis("info", path, check=False)
    assert cli.returncode != 0
    assert cli.stderr.strip() == f"volvis: {error.value}"
