"""Shared fixtures: the volvis command beside the module, the shared datasets, and
rendering a file with the command for comparison."""

import os
import pathlib
import subprocess

import numpy
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def dicom_dataset(sop_class):
    """A little-endian explicit-VR DICOM data set of SOP class `sop_class` with its file
    meta information and a new SOP Instance UID, for the tests to fill in and save."""
    from pydicom.dataset import Dataset, FileMetaDataset
    from pydicom.uid import ExplicitVRLittleEndian, generate_uid
    meta = FileMetaDataset()
    meta.MediaStorageSOPClassUID = sop_class
    meta.MediaStorageSOPInstanceUID = generate_uid()
    meta.TransferSyntaxUID = ExplicitVRLittleEndian
    ds = Dataset()
    ds.file_meta = meta
    ds.preamble = b"\0" * 128
    ds.is_little_endian, ds.is_implicit_VR = True, False
    ds.SOPClassUID, ds.SOPInstanceUID = sop_class, meta.MediaStorageSOPInstanceUID
    return ds


def volvis_binary():
    return os.environ.get("VOLVIS_BINARY", str(REPO / "build" / "volvis"))


def run_volvis(*args, check=True):
    """Runs the volvis command; returns the CompletedProcess (text output)."""
    result = subprocess.run([volvis_binary(), *map(str, args)], capture_output=True,
                            text=True, stdin=subprocess.DEVNULL)
    if check and result.returncode != 0:
        raise AssertionError(f"volvis {' '.join(map(str, args))} failed: {result.stderr}")
    return result


def read_png(path):
    from PIL import Image as PILImage

    with PILImage.open(path) as image:
        return numpy.asarray(image.convert("RGBA"))


@pytest.fixture
def cli_render(tmp_path):
    """cli_render(volume_argument, *flags) -> (the PNG's bytes, its pixels (H, W, 4))."""
    count = [0]

    def render(*args):
        count[0] += 1
        out = tmp_path / f"cli-{count[0]}.png"
        run_volvis("render", *args, "-o", out)
        return out.read_bytes(), read_png(out)

    return render


@pytest.fixture
def saved_png(tmp_path):
    """saved_png(image) -> the bytes of image.save()'s file."""

    def save(image):
        out = tmp_path / "python.png"
        image.save(out)
        return out.read_bytes()

    return save


@pytest.fixture
def datasets():
    """The shared datasets folder. Tests on it skip when it is missing, except under
    CI=true, where they fail: CI must never pass by skipping the tests on real data."""
    folder = pathlib.Path(os.environ.get("VOLVIS_DATASETS", REPO.parent / "shared" / "datasets"))
    if not folder.is_dir():
        message = f"shared datasets missing at {folder}"
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)
    return folder
