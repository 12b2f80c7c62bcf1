"""Compressed DICOM series as GDCM's gdcmconv writes them (libgdcm-tools): decoded the
same as the uncompressed series, and a slice GDCM cannot decode fails the read with its
name, wherever it lies in the series."""

import subprocess

import numpy
import pydicom
import pytest
from pydicom.uid import CTImageStorage, generate_uid

import volvis
from conftest import REPO, dicom_dataset

SERIES = generate_uid()


def write_slice(path, pixels, z):
    ds = dicom_dataset(CTImageStorage)
    ds.StudyInstanceUID, ds.SeriesInstanceUID, ds.Modality = generate_uid(), SERIES, "CT"
    ds.ImageOrientationPatient = [1, 0, 0, 0, 1, 0]
    ds.ImagePositionPatient = [0, 0, float(z)]
    ds.PixelSpacing = [1, 1]
    ds.Rows, ds.Columns = pixels.shape
    ds.SamplesPerPixel, ds.PhotometricInterpretation = 1, "MONOCHROME2"
    ds.BitsAllocated, ds.BitsStored, ds.HighBit, ds.PixelRepresentation = 16, 16, 15, 0
    ds.PixelData = pixels.astype("<u2").tobytes()
    ds.save_as(path, write_like_original=False)


def jpegls_series(folder, volume):
    plain = folder.parent / "plain"
    plain.mkdir()
    folder.mkdir()
    for z, pixels in enumerate(volume):
        write_slice(plain / f"{z}.dcm", pixels, z)
        subprocess.run(["gdcmconv", "--jpegls", plain / f"{z}.dcm", folder / f"{z}.dcm"],
                       check=True)
    assert pydicom.dcmread(folder / "0.dcm").file_meta.TransferSyntaxUID == "1.2.840.10008.1.2.4.80"


def phantom(n=6):
    rng = numpy.random.default_rng(3)
    return rng.integers(0, 4096, size=(n, 8, 8)).astype(numpy.uint16)


def test_a_jpeg_ls_series_reads_as_its_pixels(tmp_path):
    volume = phantom()
    jpegls_series(tmp_path / "jpegls", volume)
    read = volvis.read(tmp_path / "jpegls")
    numpy.testing.assert_array_equal(numpy.asarray(read), volume)


@pytest.mark.parametrize("bad", [0, 3, 5])
def test_a_slice_that_cannot_be_decoded_is_named(tmp_path, bad):
    jpegls_series(tmp_path / "jpegls", phantom())
    # A JPEG stream on which GDCM's decoder stops the program, made a slice of the series.
    broken = pydicom.dcmread(REPO / "fuzz" / "regressions" /
                             "dicom-jpeg-stream-with-a-warning.dcm")
    broken.SeriesInstanceUID = SERIES
    broken.ImagePositionPatient = [0, 0, float(bad)]
    broken.ImageOrientationPatient = [1, 0, 0, 0, 1, 0]
    target = tmp_path / "jpegls" / f"{bad}.dcm"
    broken.save_as(target)
    with pytest.raises(volvis.Error, match=f"^{target}: cannot decode the compressed pixel "
                                           "data$"):
        volvis.read(tmp_path / "jpegls")
