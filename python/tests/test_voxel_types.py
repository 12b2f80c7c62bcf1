"""Every reader takes the element types VolVis has no voxel type for by the one rule of
docs/formats.md ("Voxel types"): int8 as int16, exactly; int32, uint32 and float64 as
float32, rounded where float32 cannot hold a value, with a note. The files come from
the libraries that write them (nibabel, tifffile, pydicom) or are NRRD and MetaImage
text headers beside numpy's bytes, or numpy's bytes alone (raw)."""

import nibabel
import numpy
import pydicom
import pytest
import tifffile
from pydicom.uid import SecondaryCaptureImageStorage, generate_uid

import volvis
from conftest import dicom_dataset

# Values at the edges of each type, and some float32 cannot hold: 2^24 + 1, 2^31 - 1,
# 0.1. Shaped [z, y, x] = 3 x 4 x 5.
EDGES = {
    "int8": [-128, -1, 0, 1, 127],
    "int32": [-(2**31), -(2**24) - 1, 0, 2**24 + 1, 2**31 - 1],
    "uint32": [0, 1, 2**24, 2**24 + 1, 2**32 - 1],
    "float64": [-1e300, 0.1, 1.0 / 3.0, 2.5, 1e-300],
}
# Values that every type and float32 hold exactly: no note.
EXACT = [0, 1, 7, 100, 127]


def volume_of(dtype, values):
    base = numpy.resize(numpy.array(values, dtype=dtype), 60).reshape(3, 4, 5)
    # Every value somewhere, also along z, not a repeated pattern only.
    return numpy.ascontiguousarray(numpy.roll(base, 1, axis=0))


def expected(data):
    kept = {"int8": numpy.int16}
    with numpy.errstate(over="ignore"):  # -1e300 is -inf in float32
        return data.astype(kept.get(data.dtype.name, numpy.float32))


def write_nifti(path, data):
    nibabel.save(nibabel.Nifti1Image(data.T, numpy.eye(4)), path)


def write_tiff(path, data):
    tifffile.imwrite(path, data, photometric="minisblack")  # one page per z slice


NRRD_TYPES = {"int8": "int8", "int32": "int", "uint32": "uint", "float64": "double"}
MET_TYPES = {"int8": "MET_CHAR", "int32": "MET_INT", "uint32": "MET_UINT",
             "float64": "MET_DOUBLE"}


def write_nrrd(path, data):
    z, y, x = data.shape
    header = (f"NRRD0004\ntype: {NRRD_TYPES[data.dtype.name]}\ndimension: 3\n"
              f"sizes: {x} {y} {z}\nendian: big\nencoding: raw\n\n")
    path.write_bytes(header.encode() + data.astype(data.dtype.newbyteorder(">")).tobytes())


def write_mhd(path, data):
    z, y, x = data.shape
    path.with_suffix(".raw").write_bytes(data.astype(data.dtype.newbyteorder("<")).tobytes())
    path.write_text(f"ObjectType = Image\nNDims = 3\nDimSize = {x} {y} {z}\n"
                    f"ElementType = {MET_TYPES[data.dtype.name]}\n"
                    f"BinaryDataByteOrderMSB = False\nElementDataFile = {path.stem}.raw\n")


WRITERS = {"nii": write_nifti, "tif": write_tiff, "nrrd": write_nrrd, "mhd": write_mhd}


@pytest.mark.parametrize("extension", sorted(WRITERS))
@pytest.mark.parametrize("dtype", sorted(EDGES))
def test_types_are_converted_by_one_rule(tmp_path, capfd, extension, dtype):
    data = volume_of(dtype, EDGES[dtype])
    path = tmp_path / f"volume.{extension}"
    WRITERS[extension](path, data)
    read = volvis.read(path)
    want = expected(data)
    assert read.dtype == want.dtype
    numpy.testing.assert_array_equal(numpy.asarray(read), want)
    note = capfd.readouterr().err
    if dtype == "int8":
        assert "not exact" not in note
    else:
        changed = numpy.count_nonzero(want.astype(numpy.float64) != data.astype(numpy.float64))
        assert f"{changed} of 60 {dtype} values are not exact in float32" in note


@pytest.mark.parametrize("extension", sorted(WRITERS))
@pytest.mark.parametrize("dtype", sorted(EDGES))
def test_values_float32_holds_come_without_a_note(tmp_path, capfd, extension, dtype):
    data = volume_of(dtype, EXACT)
    path = tmp_path / f"volume.{extension}"
    WRITERS[extension](path, data)
    numpy.testing.assert_array_equal(numpy.asarray(volvis.read(path)), expected(data))
    assert "not exact" not in capfd.readouterr().err


@pytest.mark.parametrize("dtype", sorted(EDGES))
def test_raw_files_of_every_type(tmp_path, capfd, dtype):
    data = volume_of(dtype, EDGES[dtype])
    path = tmp_path / "volume.raw"
    path.write_bytes(data.astype(data.dtype.newbyteorder(">")).tobytes())
    read = volvis.read(path, raw_dims="5x4x3", raw_type=dtype, byte_order="big")
    want = expected(data)
    assert read.dtype == want.dtype
    numpy.testing.assert_array_equal(numpy.asarray(read), want)
    changed = numpy.count_nonzero(want.astype(numpy.float64) != data.astype(numpy.float64))
    assert (f"{changed} of 60 {dtype} values are not exact" in capfd.readouterr().err) == (
        changed > 0)


def test_raw_sizes_count_the_stored_bytes(tmp_path):
    path = tmp_path / "short.raw"
    path.write_bytes(bytes(4 * 59))
    with pytest.raises(volvis.Error, match="truncated: 5x4x3 int32 voxels need 240 bytes"):
        volvis.read(path, raw_dims="5x4x3", raw_type="int32")


def write_dicom(path, frame, bits, signed):
    ds = dicom_dataset(SecondaryCaptureImageStorage)
    ds.StudyInstanceUID, ds.SeriesInstanceUID = generate_uid(), generate_uid()
    ds.Modality = "OT"
    ds.Rows, ds.Columns = frame.shape
    ds.SamplesPerPixel, ds.PhotometricInterpretation = 1, "MONOCHROME2"
    ds.BitsAllocated, ds.BitsStored, ds.HighBit = bits, bits, bits - 1
    ds.PixelRepresentation = int(signed)
    ds.PixelData = frame.astype(frame.dtype.newbyteorder("<")).tobytes()
    ds.save_as(path, write_like_original=False)
    numpy.testing.assert_array_equal(pydicom.dcmread(path).pixel_array, frame)


@pytest.mark.parametrize("dtype", ["int8", "int32", "uint32"])
def test_dicom_types_follow_the_same_rule(tmp_path, capfd, dtype):
    frame = volume_of(dtype, EDGES[dtype])[0]
    path = tmp_path / "image.dcm"
    write_dicom(path, frame, frame.dtype.itemsize * 8, frame.dtype.kind == "i")
    read = volvis.read(path)
    want = expected(frame)
    assert read.dtype == want.dtype
    numpy.testing.assert_array_equal(numpy.asarray(read)[0], want)
    changed = numpy.count_nonzero(want.astype(numpy.float64) != frame.astype(numpy.float64))
    note = capfd.readouterr().err
    assert (f"{changed} of 20 {dtype} values are not exact" in note) == (changed > 0)


def test_two_dimensional_images_are_one_slice_volumes(tmp_path):
    image = numpy.arange(12, dtype=numpy.uint16).reshape(3, 4)  # [y, x]
    nifti = tmp_path / "image.nii"
    nibabel.save(nibabel.Nifti1Image(image.T, numpy.eye(4)), nifti)
    nrrd = tmp_path / "image.nrrd"
    nrrd.write_bytes(b"NRRD0004\ntype: ushort\ndimension: 2\nsizes: 4 3\nspacings: 0.5 2\n"
                     b"endian: little\nencoding: raw\n\n" + image.astype("<u2").tobytes())
    mhd = tmp_path / "image.mhd"
    mhd.with_suffix(".raw").write_bytes(image.astype("<u2").tobytes())
    mhd.write_text("ObjectType = Image\nNDims = 2\nDimSize = 4 3\nElementSpacing = 0.5 2\n"
                   "ElementType = MET_USHORT\nElementDataFile = image.raw\n")
    tiff = tmp_path / "image.tif"
    tifffile.imwrite(tiff, image)
    for path in (nifti, nrrd, mhd, tiff):
        read = volvis.read(path)
        assert read.dims == (4, 3, 1), path
        numpy.testing.assert_array_equal(numpy.asarray(read), image[numpy.newaxis])
    assert volvis.read(nrrd).spacing == (0.5, 2.0, 1.0)
    assert volvis.read(mhd).spacing == (0.5, 2.0, 1.0)


def test_four_dimensional_data_names_how_to_pick_one_volume(tmp_path):
    nrrd = tmp_path / "vectors.nrrd"
    nrrd.write_bytes(b"NRRD0004\ntype: uchar\ndimension: 4\nsizes: 3 2 2 2\n"
                     b"encoding: raw\n\n" + bytes(24))
    with pytest.raises(volvis.Error, match=r"holds 3 values per voxel .*unu slice"):
        volvis.read(nrrd)
    mhd = tmp_path / "series.mhd"
    mhd.with_suffix(".raw").write_bytes(bytes(16))
    mhd.write_text("ObjectType = Image\nNDims = 4\nDimSize = 2 2 2 2\n"
                   "ElementType = MET_UCHAR\nElementDataFile = series.raw\n")
    with pytest.raises(volvis.Error, match=r"NDims: 4: the file holds 2 volumes"):
        volvis.read(mhd)
