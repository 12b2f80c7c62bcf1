"""TIFF stacks as ImageJ, OME-TIFF and microscope software write them (here tifffile):
the spacing of their descriptions, hyperstacks refused by name, and reduced-resolution
pages left out of the volume."""

import numpy
import pytest
import tifffile

import volvis


def stack(z=6, y=5, x=4, dtype=numpy.uint16):
    return numpy.arange(z * y * x, dtype=dtype).reshape(z, y, x)


def test_imagej_spacing_in_millimetres(tmp_path):
    data = stack()
    path = tmp_path / "imagej.tif"
    # ImageJ keeps the pixel size as XResolution/YResolution (pixels per unit) and the
    # z step as spacing= in its ImageDescription, all in unit=.
    tifffile.imwrite(path, data, imagej=True, resolution=(1 / 0.25, 1 / 0.5),
                     metadata={"spacing": 2.0, "unit": "um", "axes": "ZYX"})
    read = volvis.read(path)
    assert read.dims == (4, 5, 6)
    numpy.testing.assert_array_equal(numpy.asarray(read), data)
    assert read.spacing == pytest.approx((0.25e-3, 0.5e-3, 2.0e-3))


def test_imagej_micro_sign_and_millimetre_units(tmp_path):
    path = tmp_path / "mm.tif"
    tifffile.imwrite(path, stack(), imagej=True, resolution=(2.0, 2.0),
                     metadata={"spacing": 3.0, "unit": "mm", "axes": "ZYX"})
    assert volvis.read(path).spacing == pytest.approx((0.5, 0.5, 3.0))
    path = tmp_path / "micro.tif"
    tifffile.imwrite(path, stack(), imagej=True, resolution=(10.0, 10.0),
                     metadata={"spacing": 1.0, "unit": "\\u00B5m", "axes": "ZYX"})
    assert volvis.read(path).spacing == pytest.approx((1e-4, 1e-4, 1e-3))


@pytest.mark.parametrize("axes, shape, message", [
    ("TZYX", (2, 3, 5, 4), "ImageJ hyperstack of 1 channels x 3 slices x 2 time points"),
    ("ZCYX", (3, 2, 5, 4), "ImageJ hyperstack of 2 channels x 3 slices x 1 time points"),
])
def test_imagej_hyperstacks_are_refused_by_name(tmp_path, axes, shape, message):
    path = tmp_path / "hyperstack.tif"
    tifffile.imwrite(path, numpy.zeros(shape, numpy.uint8), imagej=True,
                     metadata={"axes": axes})
    assert len(tifffile.TiffFile(path).pages) == numpy.prod(shape[:-2])
    with pytest.raises(volvis.Error, match=message):
        volvis.read(path)


def test_imagej_channel_and_time_pick_one_volume(tmp_path):
    # Every voxel tells its time point, slice and channel: 100 t + 10 z + c.
    t, z, c = numpy.meshgrid(range(2), range(3), range(4), indexing="ij")
    values = (100 * t + 10 * z + c).astype(numpy.uint16)
    data = numpy.broadcast_to(values[..., None, None], (2, 3, 4, 5, 6)).copy()
    path = tmp_path / "tzc.tif"
    tifffile.imwrite(path, data, imagej=True, metadata={"axes": "TZCYX"})
    read = volvis.read(path, channel=3, time=2)
    assert read.dims == (6, 5, 3)
    numpy.testing.assert_array_equal(numpy.asarray(read), data[1, :, 2])
    with pytest.raises(volvis.Error, match="choose one volume with --channel 1 to 4 and "
                                           "--time 1 to 2"):
        volvis.read(path, channel=3)
    with pytest.raises(volvis.Error, match="which has no channel 5 at time point 1"):
        volvis.read(path, channel=5, time=1)


def test_ome_dimension_order_picks_the_pages(tmp_path):
    c, z = numpy.meshgrid(range(2), range(3), indexing="ij")
    data = numpy.broadcast_to((10 * z + c).astype(numpy.uint8)[..., None, None],
                              (2, 3, 4, 5)).copy()
    path = tmp_path / "czyx.ome.tif"
    tifffile.imwrite(path, data, ome=True, photometric="minisblack",
                     metadata={"axes": "CZYX"})
    assert 'DimensionOrder="XYZCT"' in tifffile.TiffFile(path).pages[0].description
    numpy.testing.assert_array_equal(numpy.asarray(volvis.read(path, channel=2)), data[1])


def test_channel_of_a_plain_stack_is_an_error(tmp_path):
    path = tmp_path / "plain.tif"
    tifffile.imwrite(path, stack(), photometric="minisblack")
    with pytest.raises(volvis.Error, match="has one channel and one time point"):
        volvis.read(path, channel=2)


def test_ome_physical_size_gives_the_spacing(tmp_path):
    data = stack(dtype=numpy.uint8)
    path = tmp_path / "cells.ome.tif"
    tifffile.imwrite(path, data, ome=True, photometric="minisblack", metadata={
        "axes": "ZYX", "PhysicalSizeX": 0.2, "PhysicalSizeY": 0.3, "PhysicalSizeZ": 1.5,
        "PhysicalSizeZUnit": "nm"})
    read = volvis.read(path)
    numpy.testing.assert_array_equal(numpy.asarray(read), data)
    # micrometres by default, nanometres where the unit says so
    assert read.spacing == pytest.approx((0.2e-3, 0.3e-3, 1.5e-6))


def test_ome_hyperstacks_are_refused_by_name(tmp_path):
    path = tmp_path / "time.ome.tif"
    tifffile.imwrite(path, numpy.zeros((2, 3, 5, 4), numpy.uint8), ome=True,
                     photometric="minisblack",
                     metadata={"axes": "TZYX"})
    with pytest.raises(volvis.Error, match="OME-TIFF hyperstack of 1 channels x 3 slices "
                                           "x 2 time points"):
        volvis.read(path)


def test_reduced_resolution_pages_are_skipped(tmp_path):
    data = stack(z=3, y=8, x=6)
    path = tmp_path / "with-thumbnails.tif"
    with tifffile.TiffWriter(path) as tiff:
        for page in data:
            tiff.write(page, photometric="minisblack")
            # A half-size preview after every slice, as Zeiss LSM files hold them.
            tiff.write(page[::2, ::2], photometric="minisblack", subfiletype=1)
    assert len(tifffile.TiffFile(path).pages) == 6
    read = volvis.read(path)
    assert read.dims == (6, 8, 3)
    numpy.testing.assert_array_equal(numpy.asarray(read), data)


def test_sub_ifd_pyramids_are_not_slices(tmp_path):
    data = stack(z=2, y=8, x=8)
    path = tmp_path / "pyramid.tif"
    with tifffile.TiffWriter(path) as tiff:
        for page in data:
            tiff.write(page, photometric="minisblack", subifds=1)
            tiff.write(page[::2, ::2], photometric="minisblack", subfiletype=1)
    read = volvis.read(path)
    numpy.testing.assert_array_equal(numpy.asarray(read), data)
