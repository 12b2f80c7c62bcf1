"""OME-Zarr stores both ways: written by Debian's python3-zarr (zarr 2.x, numcodecs) and
read by volvis voxel for voxel, and written by volvis and opened by zarr."""

import json

# Debian's python3-zarr (scripts/install-deps.sh): missing, the tests fail, not skip.
import numcodecs
import numpy
import pytest
import zarr

import volvis
from conftest import run_volvis


def analytic(shape, dtype):
    """A volume [z, y, x] whose every voxel tells where it is."""
    z, y, x = numpy.indices(shape)
    if numpy.dtype(dtype).kind == "f":
        return (numpy.sin(0.1 * x) * numpy.cos(0.2 * y) + 0.5 * z).astype(dtype)
    if numpy.dtype(dtype) == numpy.uint8:
        return ((x + 2 * y + 3 * z) % 256).astype(dtype)
    if numpy.dtype(dtype) == numpy.int16:
        return (-3000 + 11 * x - 5 * y + 70 * z).astype(dtype)
    return (40000 + x + 100 * y + 7 * z).astype(dtype)


COMPRESSORS = {
    "none": None,
    "zlib": numcodecs.Zlib(level=3),
    "gzip": numcodecs.GZip(level=5),
    "blosc-lz4": numcodecs.Blosc(cname="lz4", clevel=5, shuffle=numcodecs.Blosc.SHUFFLE),
    "blosc-zstd-bit": numcodecs.Blosc(cname="zstd", clevel=3,
                                      shuffle=numcodecs.Blosc.BITSHUFFLE),
}


@pytest.mark.parametrize("separator", [".", "/"])
@pytest.mark.parametrize("compressor", COMPRESSORS)
@pytest.mark.parametrize("dtype", ["|u1", "<u2", ">u2", "<i2", ">i2", "<f4", ">f4"])
def test_zarr_array_reads_voxel_exactly(tmp_path, dtype, compressor, separator):
    # 37 x 70 x 130 in chunks of 16 x 32 x 48: edge chunks on every axis.
    shape = (37, 70, 130)
    path = tmp_path / "array.zarr"
    array = zarr.open_array(str(path), mode="w", shape=shape, chunks=(16, 32, 48),
                            dtype=dtype, compressor=COMPRESSORS[compressor], fill_value=9,
                            dimension_separator=separator)
    data = analytic(shape, dtype)
    # Leave the chunks of x >= 96, z >= 32 unwritten: they read as the fill value.
    data[32:, :, 96:] = 9
    array[:32] = data[:32]
    array[32:, :, :96] = data[32:, :, :96]
    chunk_files = [p for p in path.rglob("*") if p.is_file() and not p.name.startswith(".")]
    assert len(chunk_files) == 3 * 3 * 3 - 3, "the missing chunks are not missing"

    volume = volvis.read(path)
    assert volume.dims == (130, 70, 37)
    assert numpy.asarray(volume).dtype == numpy.dtype(dtype).newbyteorder("=")
    numpy.testing.assert_array_equal(numpy.asarray(volume), data)


def test_ome_zarr_group_from_zarr_with_scales(tmp_path):
    path = tmp_path / "image.ome.zarr"
    group = zarr.open_group(str(path), mode="w")
    data = analytic((20, 30, 40), "<u2")
    group.create_dataset("s0", data=data, chunks=(8, 8, 8), dimension_separator="/")
    group.create_dataset("s1", data=data[::2, ::2, ::2], chunks=(8, 8, 8),
                         dimension_separator="/")
    group.attrs["multiscales"] = [{
        "version": "0.4",
        "axes": [{"name": a, "type": "space", "unit": "micrometer"} for a in "zyx"],
        "datasets": [
            {"path": "s0", "coordinateTransformations": [{"type": "scale",
                                                          "scale": [2.0, 0.5, 0.25]}]},
            {"path": "s1", "coordinateTransformations": [{"type": "scale",
                                                          "scale": [4.0, 1.0, 0.5]}]},
        ],
    }]
    volume = volvis.read(path)
    assert volume.spacing == pytest.approx((0.25, 0.5, 2.0))
    numpy.testing.assert_array_equal(numpy.asarray(volume), data)
    level1 = volvis.read(path / "s1")
    assert level1.spacing == pytest.approx((0.5, 1.0, 4.0))
    numpy.testing.assert_array_equal(numpy.asarray(level1), data[::2, ::2, ::2])


def test_ome_zarr_translations_from_zarr_place_each_level(tmp_path):
    # OME-NGFF 0.4: a dataset's scale, then its translation, then the multiscale's
    # scale and translation: position = ((index * s + t) * S) + T, per axis.
    path = tmp_path / "placed.ome.zarr"
    group = zarr.open_group(str(path), mode="w")
    data = analytic((6, 8, 10), "|u1")
    group.create_dataset("a", data=data, chunks=(4, 4, 4))
    group.create_dataset("b", data=data[::2, ::2, ::2], chunks=(4, 4, 4))
    group.attrs["multiscales"] = [{
        "version": "0.4",
        "axes": [{"name": a, "type": "space", "unit": "micrometer"} for a in "zyx"],
        "datasets": [
            {"path": "a", "coordinateTransformations": [
                {"type": "scale", "scale": [3.0, 2.0, 1.0]},
                {"type": "translation", "translation": [-6.0, 4.0, 10.0]}]},
            {"path": "b", "coordinateTransformations": [
                {"type": "scale", "scale": [6.0, 4.0, 2.0]},
                {"type": "translation", "translation": [-4.5, 5.0, 10.5]}]},
        ],
        "coordinateTransformations": [
            {"type": "scale", "scale": [0.5, 0.25, 2.0]},
            {"type": "translation", "translation": [100.0, 200.0, 300.0]}],
    }]
    for level, scale, translation in [("", (3.0, 2.0, 1.0), (-6.0, 4.0, 10.0)),
                                      ("/b", (6.0, 4.0, 2.0), (-4.5, 5.0, 10.5))]:
        read = json.loads(run_volvis("info", "--json", f"{path}{level}").stdout)
        zyx_spacing = numpy.multiply(scale, (0.5, 0.25, 2.0))
        zyx_origin = numpy.multiply(translation, (0.5, 0.25, 2.0)) + (100, 200, 300)
        assert read["spacing"] == pytest.approx(zyx_spacing[::-1])
        assert read["orientation"]["origin"] == pytest.approx(zyx_origin[::-1])
        assert read["orientation"]["axes"] == [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
        assert read["orientation"]["anatomy"] is None  # a sample's space, no patient


def test_volvis_store_keeps_the_origin_of_every_level(tmp_path):
    source = tmp_path / "placed.nrrd"
    source.write_bytes(b"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 70 3 2\n"
                       b"space: scanner-xyz\n"
                       b"space directions: (0.5,0,0) (0,1,0) (0,0,2)\n"
                       b"space origin: (-10,20,30)\nencoding: raw\n\n" + bytes(420))
    out = tmp_path / "placed.ome.zarr"
    run_volvis("convert", source, out)
    for level, shift in [("", 0.0), ("/1", 0.5)]:  # level 1: voxel centres of 2x2x2
        read = json.loads(run_volvis("info", "--json", f"{out}{level}").stdout)
        expected = numpy.array([-10, 20, 30]) + shift * numpy.array([0.5, 1, 2])
        assert read["orientation"]["origin"] == pytest.approx(expected)
    # zarr's own view of it: the translation of level 0 is the origin, z y x.
    transformations = zarr.open_group(str(out), mode="r").attrs["multiscales"][0][
        "datasets"][0]["coordinateTransformations"]
    assert transformations[1] == {"type": "translation", "translation": [30, 20, -10]}


def two_by_two_mean(level, integers):
    """The next pyramid level, by numpy: the mean of each 2x2x2 block of the voxels
    there are (odd sizes give blocks of one along that axis), rounded half away from zero
    for integers."""
    values = level.astype(numpy.float64)
    sums = numpy.zeros(tuple((n + 1) // 2 for n in level.shape))
    counts = numpy.zeros_like(sums)
    for dz in (0, 1):
        for dy in (0, 1):
            for dx in (0, 1):
                part = values[dz::2, dy::2, dx::2]
                sums[:part.shape[0], :part.shape[1], :part.shape[2]] += part
                counts[:part.shape[0], :part.shape[1], :part.shape[2]] += 1
    mean = sums / counts
    if integers:
        mean = numpy.sign(mean) * numpy.floor(numpy.abs(mean) + 0.5)
    return mean


@pytest.mark.parametrize("compression,codec", [("zlib", "zlib"), ("none", None)])
def test_write_takes_the_chunk_compression(tmp_path, compression, codec):
    data = analytic((20, 30, 40), "uint16")
    path = tmp_path / "v.ome.zarr"
    volvis.write(volvis.Volume(data), path, compression=compression)
    array = zarr.open(str(path), mode="r")["0"]
    assert (array.compressor.codec_id if array.compressor else None) == codec
    numpy.testing.assert_array_equal(array[:], data)


@pytest.mark.parametrize("dtype", ["uint8", "uint16", "int16", "float32"])
def test_volvis_store_opens_in_zarr(tmp_path, dtype):
    data = analytic((67, 131, 70), dtype)
    path = tmp_path / "v.ome.zarr"
    volvis.write(volvis.Volume(data, spacing=(0.5, 0.75, 2.0)), path)

    group = zarr.open(str(path), mode="r")
    multiscale = group.attrs["multiscales"][0]
    assert multiscale["version"] == "0.4"
    assert [(a["name"], a["type"]) for a in multiscale["axes"]] == [
        ("z", "space"), ("y", "space"), ("x", "space")]
    assert [d["path"] for d in multiscale["datasets"]] == ["0", "1", "2"]
    expected = data.astype(numpy.float64)
    for k, dataset in enumerate(multiscale["datasets"]):
        scale = dataset["coordinateTransformations"][0]["scale"]
        assert scale == pytest.approx([2.0 * 2**k, 0.75 * 2**k, 0.5 * 2**k])
        array = group[dataset["path"]]
        assert array.chunks == (64, 64, 64)
        assert array.dtype == numpy.dtype(dtype)
        assert array.compressor.codec_id == "blosc"
        if k > 0:
            # Each level is stored, so the next is the mean of the stored values.
            expected = two_by_two_mean(expected, dtype != "float32")
            expected = expected.astype(dtype).astype(numpy.float64)
        numpy.testing.assert_allclose(array[:], expected, rtol=0,
                                      atol=1e-6 if dtype == "float32" else 0)
        # The volvis key: every chunk's range, chunks in C order of the chunk grid.
        ranges = array.attrs["volvis"]
        grid = [range(0, n, 64) for n in array.shape]
        minima = [array[z:z + 64, y:y + 64, x:x + 64].min()
                  for z in grid[0] for y in grid[1] for x in grid[2]]
        maxima = [array[z:z + 64, y:y + 64, x:x + 64].max()
                  for z in grid[0] for y in grid[1] for x in grid[2]]
        assert ranges["chunk_min"] == pytest.approx(minima)
        assert ranges["chunk_max"] == pytest.approx(maxima)
    assert group["2"].shape == (17, 33, 18)  # 67 -> 34 -> 17, 131 -> 66 -> 33, ...


@pytest.mark.parametrize("compression,codec_id", [("none", None), ("zlib", "zlib"),
                                                  ("blosc", "blosc")])
def test_convert_compression(tmp_path, compression, codec_id):
    data = analytic((30, 40, 50), "int16")
    source = tmp_path / "source.nrrd"
    volvis.write(volvis.Volume(data), source)
    out = tmp_path / "out.ome.zarr"
    run_volvis("convert", source, out, "--compression", compression)
    array = zarr.open(str(out), mode="r")["0"]
    assert (array.compressor.codec_id if array.compressor else None) == codec_id
    numpy.testing.assert_array_equal(array[:], data)
    zarray = json.loads((out / "0" / ".zarray").read_text())
    assert zarray["dimension_separator"] == "/"
    assert (out / "0" / "0" / "0" / "0").is_file()


def test_convert_refuses_an_existing_output(tmp_path):
    out = tmp_path / "out.ome.zarr"
    out.mkdir()
    result = run_volvis("convert", "builtin:sphere:8", out, check=False)
    assert result.returncode != 0
    assert "already exists" in result.stderr and len(result.stderr.splitlines()) == 1
    assert list(out.iterdir()) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.ome.zarr"]


def test_corrupt_chunk_from_zarr_is_a_one_line_error(tmp_path):
    path = tmp_path / "array.zarr"
    zarr.array(analytic((8, 8, 8), "<u2"), chunks=(4, 4, 4), store=str(path),
               compressor=numcodecs.Blosc())
    chunk = path / "1.0.1"
    chunk.write_bytes(chunk.read_bytes()[:20])
    with pytest.raises(volvis.Error) as error:
        volvis.read(path)
    message = str(error.value)
    assert "1.0.1" in message and "\n" not in message
