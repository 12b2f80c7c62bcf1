"""Volumes from the libraries people load them with (nibabel, pydicom, tifffile) render
the same image as `volvis render` on the file itself."""

import sys

# Debian's python3-nibabel, python3-pydicom and python3-tifffile (scripts/install-deps.sh):
# missing, the tests fail rather than skip.
import nibabel
import numpy
import pytest
import tifffile

import volvis
from conftest import REPO

sys.path.insert(0, str(REPO / "examples" / "python"))
import dicom_series  # noqa: E402  (examples/python/dicom_series.py: pydicom both ways)


def phantom(dtype, n=40):
    """A CT-like test volume [z, y, x] of the given type, not a cube."""
    values = numpy.asarray(volvis.builtin("ct-like", n))[:, 2:-3, 1:]
    if numpy.dtype(dtype).kind == "f":
        return (values / 255.0).astype(dtype)
    return values.astype(dtype)


def assert_same_render(cli_render, path, volume, *flags):
    kwargs = {}
    for flag, value in zip(flags[::2], flags[1::2]):
        kwargs[flag.lstrip("-").replace("-", "_")] = value
    _, expected = cli_render(path, *flags)
    image = volvis.render(volume, **kwargs)
    numpy.testing.assert_array_equal(numpy.asarray(image), expected)


@pytest.mark.parametrize("dtype", ["int16", "uint8", "float32"])
def test_nibabel(tmp_path, cli_render, dtype):
    data = phantom(dtype)
    path = tmp_path / "ct.nii"
    # nibabel indexes [x, y, z]; the transpose of the [z, y, x] array is that view. No
    # affine (sform and qform codes 0): a file with one has a patient's default view,
    # which a Volume made from the array alone does not know (test_orientation.py).
    nifti = nibabel.Nifti1Image(data.T, None)
    nifti.header.set_zooms((0.8, 0.9, 1.5))
    nibabel.save(nifti, path)

    image = nibabel.load(path)
    array = numpy.asarray(image.dataobj).T  # [z, y, x]: C order of a Fortran array
    assert array.flags.c_contiguous
    volume = volvis.Volume(array, spacing=image.header.get_zooms()[:3])
    assert numpy.shares_memory(numpy.asarray(volume), array)
    assert volume.spacing == pytest.approx((0.8, 0.9, 1.5))
    assert_same_render(cli_render, path, volume, "--mode", "composite", "--azimuth", "35",
                       "--elevation", "20", "--size", "64")
    assert_same_render(cli_render, path, volume, "--mode", "mip", "--size", "64")


def test_pydicom(tmp_path, cli_render):
    hu = phantom("int16") * 8 - 1024
    folder = tmp_path / "series"
    dicom_series.write_series(folder, hu, (0.75, 0.5, 2.5), intercept=-1024)
    array, spacing = dicom_series.read_series(folder)
    assert spacing == (0.75, 0.5, 2.5)
    numpy.testing.assert_array_equal(array, hu)
    volume = volvis.Volume(array, spacing=spacing)
    read = volvis.read(folder)  # the command's reader (GDCM) agrees
    numpy.testing.assert_array_equal(numpy.asarray(read), array)
    assert read.spacing == volume.spacing and read.dtype == numpy.int16
    assert_same_render(cli_render, folder, volume, "--mode", "iso", "--iso", "300",
                       "--azimuth", "120", "--size", "64")
    assert_same_render(cli_render, folder, volume, "--tf", "ct-bone", "--size", "64",
                       "--elevation", "-30")


@pytest.mark.parametrize("dtype", ["uint16", "float32", "uint8"])
def test_tifffile(tmp_path, cli_render, dtype):
    data = phantom(dtype)
    path = tmp_path / "stack.tif"
    tifffile.imwrite(path, data)  # one page per z slice
    array = tifffile.imread(path)
    numpy.testing.assert_array_equal(array, data)
    volume = volvis.Volume(array)
    assert_same_render(cli_render, path, volume, "--mode", "composite", "--shading",
                       "phong", "--azimuth", "200", "--size", "64")
    assert_same_render(cli_render, path, volume, "--mode", "slicer", "--size", "48")
