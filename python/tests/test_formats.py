"""VTK (.vti, legacy .vtk), MRC/CCP4, FreeSurfer MGH/MGZ and HDF5 files written by each
format's own tools (VTK 9, mrcfile, nibabel, h5py) read voxel for voxel, and VTK reads
the .vti and .vtk files `volvis convert` writes."""

import gzip

# Debian's python3-vtk9, python3-mrcfile, python3-nibabel and python3-h5py
# (scripts/install-deps.sh): missing, the tests fail rather than skip.
import h5py
import mrcfile
import nibabel
import numpy
import pytest
import vtk
from vtk.util import numpy_support

import volvis
from conftest import run_volvis

SPACING = (0.5, 0.75, 1.25)


def values(dtype, shape=(4, 5, 6)):
    """A [z, y, x] array of distinct values of `dtype`, negative ones where it has them."""
    n = numpy.prod(shape)
    v = numpy.arange(n, dtype=numpy.float64) * 7 % 97
    if numpy.dtype(dtype).kind in "if":
        v -= 40
    if numpy.dtype(dtype).kind == "f":
        v = v / 8 + 0.125
    return v.reshape(shape).astype(dtype)


def expected(data):
    """What VolVis keeps (docs/formats.md, "Voxel types"): the four voxel types as they
    are, int8 as int16, the others as float32."""
    if data.dtype in (numpy.uint8, numpy.uint16, numpy.int16, numpy.float32):
        return data
    if data.dtype == numpy.int8:
        return data.astype(numpy.int16)
    return data.astype(numpy.float32)


def assert_read(path, data, spacing=SPACING):
    volume = volvis.read(path)
    array = numpy.asarray(volume)
    want = expected(data)
    assert array.dtype == want.dtype
    numpy.testing.assert_array_equal(array, want)
    assert volume.spacing == pytest.approx(spacing)


def vtk_image(data):
    image = vtk.vtkImageData()
    image.SetDimensions(data.shape[2], data.shape[1], data.shape[0])
    image.SetSpacing(*SPACING)
    image.SetOrigin(1.0, -2.0, 3.5)
    scalars = numpy_support.numpy_to_vtk(data.ravel(), deep=True)
    scalars.SetName("density")
    image.GetPointData().SetScalars(scalars)
    return image


VTK_TYPES = ["uint8", "int8", "int16", "uint16", "int32", "uint32", "float32", "float64"]


@pytest.mark.parametrize("dtype", VTK_TYPES)
@pytest.mark.parametrize(
    "mode", ["ascii", "binary", "binary-zlib", "appended-raw", "appended-raw-zlib",
             "appended-base64", "appended-base64-zlib"])
def test_vti_written_by_vtk(tmp_path, dtype, mode):
    data = values(dtype)
    for header, order in [("UInt32", "LittleEndian"), ("UInt64", "BigEndian")]:
        path = tmp_path / f"{mode}-{header}.vti"
        writer = vtk.vtkXMLImageDataWriter()
        writer.SetFileName(str(path))
        writer.SetInputData(vtk_image(data))
        getattr(writer, f"SetHeaderTypeTo{header}")()
        getattr(writer, f"SetByteOrderTo{order}")()
        if mode.endswith("zlib"):
            writer.SetCompressorTypeToZLib()
        else:
            writer.SetCompressorTypeToNone()
        if mode == "ascii":
            writer.SetDataModeToAscii()
        elif mode.startswith("binary"):
            writer.SetDataModeToBinary()
        else:
            writer.SetDataModeToAppended()
            writer.SetEncodeAppendedData("base64" in mode)
        assert writer.Write() == 1
        assert_read(path, data)


def test_vti_chooses_the_scalars_among_several_arrays(tmp_path):
    data = values("int16")
    image = vtk_image(data)
    scalars = image.GetPointData().GetScalars()
    other = numpy_support.numpy_to_vtk(values("float32").ravel() + 9, deep=True)
    other.SetName("other")
    image.GetPointData().Initialize()
    image.GetPointData().AddArray(other)  # first in the file
    image.GetPointData().SetScalars(scalars)
    path = tmp_path / "two.vti"
    writer = vtk.vtkXMLImageDataWriter()
    writer.SetFileName(str(path))
    writer.SetInputData(image)
    assert writer.Write() == 1
    text = path.read_bytes()
    assert text.index(b'Name="other"') < text.index(b'Name="density"')
    assert_read(path, data)


@pytest.mark.parametrize("dtype", VTK_TYPES)
@pytest.mark.parametrize("writer_class", ["vtkStructuredPointsWriter", "vtkDataSetWriter"])
@pytest.mark.parametrize("binary", [True, False])
def test_legacy_vtk_written_by_vtk(tmp_path, dtype, writer_class, binary):
    data = values(dtype)
    path = tmp_path / "image.vtk"
    writer = getattr(vtk, writer_class)()
    writer.SetFileName(str(path))
    writer.SetInputData(vtk_image(data))
    if binary:
        writer.SetFileTypeToBinary()
    else:
        writer.SetFileTypeToASCII()
    assert writer.Write() == 1
    assert_read(path, data)


def read_with_vtk(path):
    reader = (vtk.vtkXMLImageDataReader() if path.suffix == ".vti"
              else vtk.vtkStructuredPointsReader())
    reader.SetFileName(str(path))
    reader.Update()
    image = reader.GetOutput()
    nx, ny, nz = image.GetDimensions()
    array = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars())
    return array.reshape(nz, ny, nx), image.GetSpacing()


@pytest.mark.parametrize("dtype", ["uint8", "int16", "uint16", "float32"])
@pytest.mark.parametrize("output", ["out.vti", "out.vti --gzip", "out.vtk"])
def test_vtk_reads_what_volvis_writes(tmp_path, dtype, output):
    data = values(dtype, (7, 50, 301))  # 105350 voxels: several 32 KiB zlib blocks
    source = tmp_path / "source.nrrd"
    volvis.write(volvis.Volume(data, spacing=SPACING), source)
    name, *flags = output.split()
    out = tmp_path / name
    run_volvis("convert", source, out, *flags)
    array, spacing = read_with_vtk(out)
    assert array.dtype == data.dtype
    numpy.testing.assert_array_equal(array, data)
    assert spacing == pytest.approx(SPACING)
    assert_read(out, data)  # and back


@pytest.mark.parametrize("dtype", ["int8", "int16", "float32", "uint16"])
def test_mrc_written_by_mrcfile(tmp_path, dtype):
    data = values(dtype)
    path = tmp_path / "map.mrc"
    with mrcfile.new(path) as mrc:
        mrc.set_data(data)
        mrc.voxel_size = SPACING
        mrc.set_extended_header(numpy.zeros(40, dtype=numpy.int32))  # skipped
        mrc.header.origin = (10.0, 20.0, 30.0)
    with mrcfile.open(path) as mrc:
        assert mrc.header.nsymbt == 160
    assert_read(path, data)


def test_mrc_axis_order(tmp_path):
    """Columns along z, rows along x, sections along y: mapc 3, mapr 1, maps 2."""
    data = values("float32")  # [z, y, x]
    path = tmp_path / "permuted.map"
    with mrcfile.new(path) as mrc:
        mrc.set_data(numpy.ascontiguousarray(data.transpose(1, 2, 0)))  # [y, x, z]
        mrc.header.mapc, mrc.header.mapr, mrc.header.maps = 3, 1, 2
        nz, ny, nx = data.shape
        mrc.header.mx, mrc.header.my, mrc.header.mz = nx, ny, nz
        mrc.header.cella = (nx * SPACING[0], ny * SPACING[1], nz * SPACING[2])
    assert_read(path, data)


@pytest.mark.parametrize("dtype", ["uint8", "int16", "int32", "float32"])
@pytest.mark.parametrize("name", ["brain.mgh", "brain.mgz"])
def test_mgh_written_by_nibabel(tmp_path, dtype, name):
    data = values(dtype)
    affine = numpy.diag([*SPACING, 1.0])
    affine[:3, 3] = (-10, 20, 5)
    # nibabel indexes [x, y, z], x fastest in the file: the transpose of [z, y, x].
    image = nibabel.freesurfer.mghformat.MGHImage(data.T, affine)
    path = tmp_path / name
    nibabel.save(image, path)
    if name.endswith(".mgz"):
        assert path.read_bytes()[:2] == b"\x1f\x8b"
    assert_read(path, data)


def test_mgh_reads_the_first_frame(tmp_path):
    frames = numpy.stack([values("float32"), values("float32") + 100])  # [t, z, y, x]
    image = nibabel.freesurfer.mghformat.MGHImage(frames.transpose(3, 2, 1, 0),
                                                  numpy.diag([*SPACING, 1.0]))
    path = tmp_path / "frames.mgz"
    nibabel.save(image, path)
    assert_read(path, frames[0])


@pytest.mark.parametrize("dtype", ["uint8", "int16", "uint16", "float32", "int32", "float64"])
@pytest.mark.parametrize("layout", ["contiguous", "chunked-gzip", "chunked-shuffle-gzip"])
def test_hdf5_written_by_h5py(tmp_path, dtype, layout):
    data = values(dtype, (9, 10, 11))
    path = tmp_path / "cells.h5"
    options = {}
    if layout != "contiguous":
        options = {"chunks": (4, 3, 5), "compression": "gzip", "compression_opts": 6,
                   "shuffle": "shuffle" in layout}
    with h5py.File(path, "w") as f:
        f.create_dataset("volume/raw", data=data, **options)
        f.create_dataset("volume/labels", data=data[:2])  # another, so naming it counts
    assert_read(f"{path}:/volume/raw", data, spacing=(1, 1, 1))
    with pytest.raises(volvis.Error, match="holds 2 datasets"):
        volvis.read(path)


def test_render_an_hdf5_dataset_as_its_voxels_in_another_file(tmp_path, cli_render):
    data = values("float32", (20, 24, 28))
    path = tmp_path / "cells.h5"
    with h5py.File(path, "w") as f:
        f.create_dataset("a/b", data=data, chunks=(8, 8, 8), compression="gzip")
    nrrd = tmp_path / "cells.nrrd"
    volvis.write(volvis.Volume(data), nrrd)
    flags = ("--mode", "composite", "--size", "48", "--azimuth", "30")
    assert cli_render(f"{path}:/a/b", *flags)[0] == cli_render(nrrd, *flags)[0]


def test_bigdataviewer_file_opens_its_full_resolution(tmp_path):
    data = values("uint16", (8, 10, 12))
    path = tmp_path / "dataset.h5"
    with h5py.File(path, "w") as f:
        f["s00/resolutions"] = numpy.array([[1, 1, 1], [2, 2, 2]], dtype=numpy.float64)
        f["s00/subdivisions"] = numpy.array([[4, 4, 4], [4, 4, 4]], dtype=numpy.int32)
        # BigDataViewer keeps uint16 as int16 cells.
        f.create_dataset("t00000/s00/0/cells", data=data.view(numpy.int16), chunks=(4, 4, 4),
                         compression="gzip")
        f.create_dataset("t00000/s00/1/cells", data=data[::2, ::2, ::2].view(numpy.int16))
    assert_read(path, data.view(numpy.int16), spacing=(1, 1, 1))


def bigdataviewer_xml(path, h5_name, voxel_size, setup=0):
    """The XML BigDataViewer writes beside its .h5 (xml.etree, as npy2bdv writes it):
    sizes x y z, the registration the voxel size's scaling."""
    from xml.etree import ElementTree as ET
    root = ET.Element("SpimData", version="0.2")
    ET.SubElement(root, "BasePath", type="relative").text = "."
    sequence = ET.SubElement(root, "SequenceDescription")
    loader = ET.SubElement(sequence, "ImageLoader", format="bdv.hdf5")
    ET.SubElement(loader, "hdf5", type="relative").text = h5_name
    view_setup = ET.SubElement(ET.SubElement(sequence, "ViewSetups"), "ViewSetup")
    ET.SubElement(view_setup, "id").text = str(setup)
    ET.SubElement(view_setup, "name").text = "channel 1"
    size = ET.SubElement(view_setup, "voxelSize")
    ET.SubElement(size, "unit").text = "micron"
    ET.SubElement(size, "size").text = " ".join(map(str, voxel_size))
    timepoints = ET.SubElement(sequence, "Timepoints", type="range")
    ET.SubElement(timepoints, "first").text = "0"
    ET.SubElement(timepoints, "last").text = "0"
    registration = ET.SubElement(ET.SubElement(root, "ViewRegistrations"),
                                 "ViewRegistration", timepoint="0", setup=str(setup))
    affine = ET.SubElement(ET.SubElement(registration, "ViewTransform", type="affine"),
                           "affine")
    sx, sy, sz = voxel_size
    affine.text = f"{sx} 0 0 0 0 {sy} 0 0 0 0 {sz} 0"
    ET.ElementTree(root).write(path, encoding="UTF-8", xml_declaration=True)


def test_bigdataviewer_voxel_size_comes_from_its_xml(tmp_path):
    data = values("uint16", (8, 10, 12))  # z y x; the XML's sizes are x y z
    path = tmp_path / "dataset.h5"
    with h5py.File(path, "w") as f:
        f.create_dataset("t00000/s00/0/cells", data=data.view(numpy.int16))
        f.create_dataset("t00000/s01/0/cells", data=data[:4].view(numpy.int16))
    bigdataviewer_xml(tmp_path / "dataset.xml", "dataset.h5", (0.5, 0.75, 2.0))
    assert_read(path, data.view(numpy.int16), spacing=(0.5, 0.75, 2.0))
    # Another setup's level, which the XML does not describe, keeps spacing 1.
    assert_read(f"{path}:/t00000/s01/0/cells", data[:4].view(numpy.int16),
                spacing=(1, 1, 1))
    # The XML opened itself, under another name: the setup it describes first.
    (tmp_path / "dataset.xml").unlink()
    bigdataviewer_xml(tmp_path / "project.xml", "dataset.h5", (0.25, 1.5, 3.0), setup=1)
    assert_read(tmp_path / "project.xml", data[:4].view(numpy.int16),
                spacing=(0.25, 1.5, 3.0))


def imaris_text(value):
    return numpy.array(list(str(value)), dtype="S1")


def test_imaris_file_opens_its_full_resolution(tmp_path):
    data = values("uint8", (5, 6, 7))
    padded = numpy.zeros((8, 8, 8), dtype=numpy.uint8)  # Imaris pads to whole chunks
    padded[:5, :6, :7] = data
    path = tmp_path / "cells.ims"
    with h5py.File(path, "w") as f:
        channel = f.create_group("DataSet/ResolutionLevel 0/TimePoint 0/Channel 0")
        channel.create_dataset("Data", data=padded, chunks=(8, 8, 8), compression="gzip")
        for axis, n in zip("XYZ", (7, 6, 5)):
            channel.attrs[f"ImageSize{axis}"] = imaris_text(n)
        low = f.create_group("DataSet/ResolutionLevel 1/TimePoint 0/Channel 0")
        low.create_dataset("Data", data=padded[::2, ::2, ::2])
        image = f.create_group("DataSetInfo/Image")
        for axis, (n, step) in enumerate(zip((7, 6, 5), SPACING)):
            image.attrs[f"ExtMin{axis}"] = imaris_text(-1.0)
            image.attrs[f"ExtMax{axis}"] = imaris_text(-1.0 + n * step)
    assert_read(path, data)


@pytest.mark.parametrize("name", ["a.vti", "a.vtk", "a.mrc", "a.mgz", "a.h5"])
def test_info_names_the_format(tmp_path, name):
    data = values("int16")
    path = tmp_path / name
    if name.endswith((".vti", ".vtk")):
        volvis.write(volvis.Volume(data, spacing=SPACING), path)
    elif name.endswith(".mrc"):
        with mrcfile.new(path) as mrc:
            mrc.set_data(data)
    elif name.endswith(".mgz"):
        nibabel.save(nibabel.freesurfer.mghformat.MGHImage(data.T, numpy.eye(4)), path)
    else:
        with h5py.File(path, "w") as f:
            f["data"] = data
    info = run_volvis("info", path).stdout
    assert "6 x 5 x 4" in info and "int16" in info, info
