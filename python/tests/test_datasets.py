"""The shared datasets (../shared/datasets) from Python and from the command. Skipped
when the datasets are missing, failed instead under CI=true."""

import numpy

import volvis

CT_HEAD_FLAGS = ["--slice-stack", "--raw-dims", "256x256", "--raw-type", "int16",
                 "--byte-order", "big", "--spacing", "1,1,2"]


def test_ct_head_read_with_the_commands_options(datasets, cli_render, saved_png):
    stack = datasets / "CThead" / "CThead"
    volume = volvis.read(stack, slice_stack=True, raw_dims=(256, 256), raw_type="int16",
                         byte_order="big", spacing=(1, 1, 2))
    assert volume.shape == (113, 256, 256) and volume.range == (0.0, 3272.0)
    flags = ["--mode", "iso", "--iso", "800", "--roll", "180", "--size", "128"]
    png, pixels = cli_render(stack, *CT_HEAD_FLAGS, *flags)
    image = volvis.render(volume, mode="iso", iso=800, roll=180, size=128)
    numpy.testing.assert_array_equal(numpy.asarray(image), pixels)
    assert saved_png(image) == png


def test_ct_head_from_numpy(datasets, cli_render):
    slices = [numpy.fromfile(datasets / "CThead" / f"CThead.{i}", dtype=">i2")
              for i in range(1, 114)]
    array = numpy.stack(slices).reshape(113, 256, 256)  # big-endian: copied once
    volume = volvis.Volume(array, spacing=(1, 1, 2))
    _, pixels = cli_render(datasets / "CThead" / "CThead", *CT_HEAD_FLAGS, "--tf",
                           "ct-bone", "--azimuth", "60", "--elevation", "15", "--size",
                           "128")
    image = volvis.render(volume, tf="ct-bone", azimuth=60, elevation=15, size=128)
    numpy.testing.assert_array_equal(numpy.asarray(image), pixels)


def test_walnut_and_nucleon(datasets, cli_render):
    walnut = volvis.read(datasets / "voreen" / "walnut.dat")
    raw = numpy.fromfile(datasets / "voreen" / "walnut.raw", "<u2").reshape(114, 96, 128)
    numpy.testing.assert_array_equal(numpy.asarray(walnut), raw)
    _, pixels = cli_render(datasets / "voreen" / "walnut.dat", "--tf", "tudelft",
                           "--size", "96")
    numpy.testing.assert_array_equal(
        numpy.asarray(volvis.render(volvis.Volume(raw), tf="tudelft", size=96)), pixels)

    nucleon = volvis.read(datasets / "voreen" / "nucleon.nrrd")
    _, pixels = cli_render(datasets / "voreen" / "nucleon.nrrd", "--mode", "mip",
                           "--size", "64")
    numpy.testing.assert_array_equal(
        numpy.asarray(volvis.render(nucleon, mode="mip", size=64)), pixels)
