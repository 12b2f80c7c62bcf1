"""DICOM slices and frames placed where their positions say, written with pydicom:
multi-frame files of the enhanced SOP classes in any frame order, files holding several
volumes refused by name, and the slice spacing taken from the positions rather than
Slice Thickness (overlapping reconstructions)."""

import numpy
import pydicom
import pytest
from pydicom.dataset import Dataset
from pydicom.uid import generate_uid

import volvis
from conftest import dicom_dataset

ENHANCED_MR = "1.2.840.10008.5.1.4.1.1.4.1"
CT = "1.2.840.10008.5.1.4.1.1.2"


def base_dataset(sop_class, rows, columns):
    ds = dicom_dataset(sop_class)
    ds.Rows, ds.Columns = rows, columns
    ds.SamplesPerPixel, ds.PhotometricInterpretation = 1, "MONOCHROME2"
    ds.BitsAllocated, ds.BitsStored, ds.HighBit, ds.PixelRepresentation = 16, 16, 15, 0
    return ds


def item(**attributes):
    ds = Dataset()
    for name, value in attributes.items():
        setattr(ds, name, value)
    return ds


def write_enhanced(path, frames, positions, temporal=None, thickness=2.5):
    """An Enhanced MR file of `frames` ([n, y, x] uint16) in file order, frame i at
    z = positions[i] mm, with Temporal Position Index temporal[i] if given."""
    n, rows, columns = frames.shape
    ds = base_dataset(ENHANCED_MR, rows, columns)
    ds.StudyInstanceUID, ds.SeriesInstanceUID = generate_uid(), generate_uid()
    ds.Modality, ds.NumberOfFrames = "MR", n
    ds.SharedFunctionalGroupsSequence = [item(
        PixelMeasuresSequence=[item(PixelSpacing=[0.5, 0.75], SliceThickness=thickness)],
        PlaneOrientationSequence=[item(ImageOrientationPatient=[1, 0, 0, 0, 1, 0])])]
    per_frame = []
    for i in range(n):
        content = item(InStackPositionNumber=i + 1)
        if temporal is not None:
            content.TemporalPositionIndex = temporal[i]
        per_frame.append(item(
            PlanePositionSequence=[item(ImagePositionPatient=[0, 0, positions[i]])],
            FrameContentSequence=[content]))
    ds.PerFrameFunctionalGroupsSequence = per_frame
    ds.PixelData = frames.astype("<u2").tobytes()
    ds.save_as(path, write_like_original=False)
    assert pydicom.dcmread(path).pixel_array.shape == frames.shape


def phantom(n=12, rows=6, columns=5):
    """Frames whose every voxel tells its slice: slice k holds 100 k + (row, column)."""
    k = numpy.arange(n)[:, None, None]
    return (100 * k + numpy.arange(rows * columns).reshape(rows, columns)).astype(numpy.uint16)


def test_frames_stored_top_down_come_out_bottom_up(tmp_path):
    volume = phantom()
    path = tmp_path / "down.dcm"
    # Frame 1 is the top slice (largest z), as many scanners store them.
    write_enhanced(path, volume[::-1], positions=[1.25 * k for k in range(12)][::-1])
    read = volvis.read(path)
    numpy.testing.assert_array_equal(numpy.asarray(read), volume)
    assert read.spacing == pytest.approx((0.75, 0.5, 1.25))  # positions, not thickness


def test_frames_in_any_order_are_placed_by_position(tmp_path):
    volume = phantom(n=3)
    path = tmp_path / "shuffled.dcm"
    write_enhanced(path, volume[[0, 2, 1]], positions=[0.0, 6.0, 3.0])
    read = volvis.read(path)
    numpy.testing.assert_array_equal(numpy.asarray(read), volume)
    assert read.spacing[2] == pytest.approx(3.0)


def test_a_file_of_two_time_points_is_refused_by_name(tmp_path):
    volume = phantom()
    path = tmp_path / "dynamic.dcm"
    frames = numpy.concatenate([volume, volume + 7])
    positions = [1.25 * k for k in range(12)] * 2
    write_enhanced(path, frames, positions, temporal=[1] * 12 + [2] * 12)
    with pytest.raises(volvis.Error, match=r"holds 2 volumes in its frames \(Temporal "
                                           r"Position Index 1 12 frames; Temporal Position "
                                           r"Index 2 12 frames\); choose one with "
                                           r"--frame-group 1 to 2"):
        volvis.read(path)


def test_frame_group_picks_one_time_point(tmp_path):
    volume = phantom()
    path = tmp_path / "dynamic.dcm"
    # Interleaved in time, each time point top down.
    frames = numpy.stack([volume[::-1], volume[::-1] + 7], axis=1).reshape(24, 6, 5)
    positions = [p for p in [1.25 * k for k in range(12)][::-1] for _ in range(2)]
    write_enhanced(path, frames, positions, temporal=[1, 2] * 12)
    read = volvis.read(path, frame_group=2)
    numpy.testing.assert_array_equal(numpy.asarray(read), volume + 7)
    assert read.spacing[2] == pytest.approx(1.25)
    numpy.testing.assert_array_equal(numpy.asarray(volvis.read(path, frame_group=1)), volume)
    with pytest.raises(volvis.Error, match="has no frame group 3; its frames hold 2"):
        volvis.read(path, frame_group=3)


def test_repeated_positions_without_a_time_index_are_refused(tmp_path):
    path = tmp_path / "twice.dcm"
    write_enhanced(path, phantom(n=4), positions=[0.0, 1.0, 0.0, 1.0])
    with pytest.raises(volvis.Error, match="frames 1 and 3 lie at the same position 0 mm "
                                           r"\(more than one volume in the file\?\)"):
        volvis.read(path)


def test_a_series_takes_its_spacing_from_the_positions(tmp_path):
    # Overlapping reconstruction: 2.5 mm thick slices every 1.25 mm.
    volume = phantom(n=5).astype(numpy.int16)
    folder = tmp_path / "series"
    folder.mkdir()
    series, study = generate_uid(), generate_uid()
    for k in (3, 0, 4, 1, 2):
        ds = base_dataset(CT, *volume.shape[1:])
        ds.StudyInstanceUID, ds.SeriesInstanceUID, ds.Modality = study, series, "CT"
        ds.PixelRepresentation = 1
        ds.ImageOrientationPatient = [1, 0, 0, 0, 1, 0]
        ds.ImagePositionPatient = [0, 0, -10 + 1.25 * k]
        ds.PixelSpacing, ds.SliceThickness = [0.5, 0.5], 2.5
        ds.PixelData = volume[k].astype("<i2").tobytes()
        ds.save_as(folder / f"{k * 3 % 5}.dcm", write_like_original=False)
    read = volvis.read(folder)
    numpy.testing.assert_array_equal(numpy.asarray(read), volume)
    assert read.spacing == pytest.approx((0.5, 0.5, 1.25))
