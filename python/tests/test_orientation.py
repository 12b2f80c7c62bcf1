"""Orientation against nibabel: the affine of a NIfTI file that nibabel writes is the one
`volvis info` prints (in LPS), and nibabel reads the affine and voxels of the NIfTI-1
files `volvis convert` writes, also after a trip through NRRD and MetaImage."""

import gzip
import json

import nibabel  # Debian's python3-nibabel (scripts/install-deps.sh)
import numpy
import pytest

from conftest import run_volvis

LPS_FROM_RAS = numpy.diag([-1.0, -1.0, 1.0])


def oblique_affine():
    """A RAS affine with a rotation about two axes, spacing 0.8 x 0.9 x 1.5, and an
    origin that float32 (NIfTI-1's srow) holds exactly."""
    a, b = 0.4, 0.25
    rz = numpy.array([[numpy.cos(a), -numpy.sin(a), 0], [numpy.sin(a), numpy.cos(a), 0],
                      [0, 0, 1]])
    rx = numpy.array([[1, 0, 0], [0, numpy.cos(b), -numpy.sin(b)],
                      [0, numpy.sin(b), numpy.cos(b)]])
    affine = numpy.eye(4)
    affine[:3, :3] = rz @ rx @ numpy.diag([0.8, 0.9, 1.5])
    affine[:3, 3] = [-90.25, 100.5, -60.125]
    return affine


def phantom(dtype):
    rng = numpy.random.default_rng(7)
    return rng.integers(0, 200, size=(9, 7, 5)).astype(dtype)  # nibabel's [x, y, z]


def info(path):
    return json.loads(run_volvis("info", "--json", path).stdout)


@pytest.mark.parametrize("code", ["scanner", "aligned"])
def test_nibabel_affine_is_what_volvis_reads(tmp_path, code):
    affine = oblique_affine()
    path = tmp_path / "oblique.nii.gz"
    image = nibabel.Nifti1Image(phantom(numpy.int16), affine)
    image.set_sform(affine, code=code)
    nibabel.save(image, path)

    read = info(path)
    zooms = numpy.linalg.norm(affine[:3, :3], axis=0)
    assert read["spacing"] == pytest.approx(zooms, abs=1e-6)
    axes = numpy.array(read["orientation"]["axes"]).T  # one column per voxel axis
    numpy.testing.assert_allclose(axes, LPS_FROM_RAS @ affine[:3, :3] / zooms, atol=1e-6)
    numpy.testing.assert_allclose(read["orientation"]["origin"],
                                  LPS_FROM_RAS @ affine[:3, 3], atol=1e-6)
    # The letters name sides of the patient, the same in RAS and LPS.
    assert read["orientation"]["anatomy"] == "".join(nibabel.aff2axcodes(affine))


@pytest.mark.parametrize("dtype", ["uint8", "int16", "uint16", "float32"])
def test_nibabel_reads_what_volvis_writes(tmp_path, dtype):
    affine = oblique_affine()
    data = phantom(dtype)
    source = tmp_path / "source.nii"
    nibabel.save(nibabel.Nifti1Image(data, affine), source)
    # Through NRRD and MetaImage, then NIfTI-1 again.
    previous = source
    for name in ["a.nrrd", "b.mha", "c.nii", "d.nii.gz"]:
        run_volvis("convert", previous, tmp_path / name)
        previous = tmp_path / name
    for name in ["c.nii", "d.nii.gz"]:
        image = nibabel.load(tmp_path / name)
        assert image.header["sform_code"] == 1 and image.header["qform_code"] == 1
        numpy.testing.assert_allclose(image.get_sform(), affine, atol=1e-5)
        numpy.testing.assert_allclose(image.get_qform(), affine, atol=1e-5)
        assert image.get_data_dtype() == numpy.dtype(dtype)
        # The header as stored: loading an image moves scl_slope to its data proxy.
        with (gzip.open if name.endswith(".gz") else open)(tmp_path / name, "rb") as f:
            stored = nibabel.Nifti1Header.from_fileobj(f)
        assert stored["scl_slope"] == 1 and stored["scl_inter"] == 0
        assert stored["vox_offset"] == 352 and stored.get_xyzt_units()[0] == "mm"
        numpy.testing.assert_array_equal(numpy.asarray(image.dataobj), data)


def anatomy(affine, shape):
    """Voxels for `affine` (RAS) of one patient, whichever way they are stored: dim
    tissue with a bright ball on the patient's left, high up, and a fainter one anterior
    and low, placed by each voxel's position from the volume's centre."""
    index = numpy.indices(shape).reshape(3, -1)
    ras = affine[:3, :3] @ index + affine[:3, 3:4]
    centre = affine[:3, :3] @ ((numpy.array(shape) - 1) / 2) + affine[:3, 3]
    d = ras - centre[:, None]
    data = numpy.full(index.shape[1], 30, numpy.uint8)
    data[numpy.linalg.norm(d - numpy.array([[0], [12], [-10]]), axis=0) < 8] = 120
    data[numpy.linalg.norm(d - numpy.array([[-12], [0], [10]]), axis=0) < 9] = 250
    return data.reshape(shape)


def test_a_mirrored_sform_shows_the_left_on_the_viewers_right(tmp_path, cli_render):
    # FSL's MNI152 template stores i towards the patient's left: sform diag(-2, 2, 2), a
    # left-handed frame. The same patient stored along RAS (i towards the right) is the
    # same image: seen from anterior, the left on the viewer's right, superior up.
    shape = (24, 20, 16)
    ras = numpy.diag([2.0, 2.0, 2.0, 1.0])
    ras[:3, 3] = [-23.0, -19.0, -15.0]
    mni = ras.copy()
    mni[0, 0], mni[0, 3] = -2.0, 23.0  # the same box, i reversed
    images = {}
    for name, affine in [("ras", ras), ("mni", mni)]:
        path = tmp_path / f"{name}.nii.gz"
        image = nibabel.Nifti1Image(anatomy(affine, shape), affine)
        image.set_sform(affine, code="mni" if name == "mni" else "scanner")
        nibabel.save(image, path)
        assert "".join(nibabel.aff2axcodes(affine)) == ("LAS" if name == "mni" else "RAS")
        scene = tmp_path / f"{name}.json"
        png, pixels = cli_render(path, "--mode", "mip", "--size", "64", "--dump-scene",
                                 scene)
        assert json.loads(scene.read_text())["view"]["mirror"] == (name == "mni")
        # The dumped scene renders the same image.
        assert cli_render(path, "--scene", scene)[0] == png
        bright = numpy.argwhere(pixels[:, :, 0] > 190)  # rows, columns of the ball
        assert len(bright) > 0
        row, column = bright.mean(axis=0)
        assert column > 36 and row < 28, name
        images[name] = pixels.astype(int)
    assert numpy.abs(images["ras"] - images["mni"]).max() <= 2
