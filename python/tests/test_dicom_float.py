"""DICOM Float Pixel Data (7fe0,0008) and Double Float Pixel Data (7fe0,0009), written
by pydicom as the Parametric Map IOD lays them out (Bits Allocated 32 or 64, no Bits
Stored, High Bit or Pixel Representation): read as float32 volumes, voxel for voxel."""

import numpy
import pydicom
import pytest
from pydicom.dataset import Dataset
from pydicom.uid import ExplicitVRBigEndian, generate_uid

import volvis
from conftest import dicom_dataset

PARAMETRIC_MAP = "1.2.840.10008.5.1.4.1.1.30"


def item(**attributes):
    ds = Dataset()
    for name, value in attributes.items():
        setattr(ds, name, value)
    return ds


def write_parametric_map(path, frames, double, big_endian=False, bits_allocated=None):
    """A multi-frame parametric map of `frames` ([n, y, x]), frame k at z = 2 k mm."""
    n, rows, columns = frames.shape
    ds = dicom_dataset(PARAMETRIC_MAP)
    if big_endian:
        ds.file_meta.TransferSyntaxUID = ExplicitVRBigEndian
        ds.is_little_endian = False
    ds.StudyInstanceUID, ds.SeriesInstanceUID = generate_uid(), generate_uid()
    ds.Modality, ds.NumberOfFrames = "MR", n
    ds.Rows, ds.Columns = rows, columns
    ds.SamplesPerPixel, ds.PhotometricInterpretation = 1, "MONOCHROME2"
    ds.BitsAllocated = bits_allocated or (64 if double else 32)
    ds.SharedFunctionalGroupsSequence = [item(
        PixelMeasuresSequence=[item(PixelSpacing=[0.5, 0.75], SliceThickness=2)],
        PlaneOrientationSequence=[item(ImageOrientationPatient=[1, 0, 0, 0, 1, 0])])]
    ds.PerFrameFunctionalGroupsSequence = [
        item(PlanePositionSequence=[item(ImagePositionPatient=[0, 0, 2 * k])])
        for k in range(n)]
    order = ">" if big_endian else "<"
    if double:
        ds.DoubleFloatPixelData = frames.astype(order + "f8").tobytes()
    else:
        ds.FloatPixelData = frames.astype(order + "f4").tobytes()
    ds.save_as(path, write_like_original=False)


def phantom(dtype, n=4, rows=6, columns=5):
    """Fractional values, negative ones, and (for float64) digits float32 cannot hold."""
    k, y, x = numpy.indices((n, rows, columns))
    return (-50.125 + 10 * k + 0.25 * y + x / 3).astype(dtype)


@pytest.mark.parametrize("big_endian", [False, True])
@pytest.mark.parametrize("double", [False, True])
def test_float_pixel_data_reads_voxel_for_voxel(tmp_path, double, big_endian):
    frames = phantom(numpy.float64 if double else numpy.float32)
    path = tmp_path / "map.dcm"
    write_parametric_map(path, frames, double, big_endian)
    numpy.testing.assert_array_equal(pydicom.dcmread(path).pixel_array, frames)

    volume = volvis.read(path)
    array = numpy.asarray(volume)
    assert array.dtype == numpy.float32
    numpy.testing.assert_array_equal(array, frames.astype(numpy.float32))
    assert volume.spacing == pytest.approx((0.75, 0.5, 2.0))
    assert volume.range == pytest.approx((frames.min(), frames.max()))


def test_bits_allocated_that_does_not_fit_the_element_is_refused(tmp_path):
    path = tmp_path / "map.dcm"
    write_parametric_map(path, phantom(numpy.float32), double=False, bits_allocated=16)
    with pytest.raises(volvis.Error, match=r"map\.dcm: Bits Allocated 16 with Float Pixel "
                                           r"Data, whose values are 32 bits"):
        volvis.read(path)
