#!/usr/bin/env python3
"""Loads a DICOM series with pydicom and renders it with VolVis: MIP and compositing
side by side, in one PNG.

    python3 examples/python/dicom_series.py [SERIES_FOLDER] [-o mip-composite.png]

Without a folder it first writes a synthetic CT series (the built-in CT-like phantom in
Hounsfield units, one file per slice) to a temporary folder and loads that.
"""

import argparse
import pathlib
import tempfile

import numpy
import pydicom

import volvis


def read_series(folder):
    """The slices of `folder` sorted along the slice normal and rescaled to Hounsfield
    units, as a [z, y, x] int16 array, and the spacing (x, y, z) in millimetres."""
    slices = [pydicom.dcmread(p) for p in sorted(pathlib.Path(folder).iterdir())
              if p.is_file()]
    # Image Orientation (Patient): the row and column directions; the normal orders the
    # slices (file names and Instance Numbers may be in any order).
    normal = numpy.cross(*numpy.reshape(slices[0].ImageOrientationPatient, (2, 3)))
    position = lambda s: float(numpy.dot(s.ImagePositionPatient, normal))  # noqa: E731
    slices.sort(key=position)
    hu = numpy.stack([s.pixel_array * float(s.RescaleSlope) + float(s.RescaleIntercept)
                      for s in slices]).astype(numpy.int16)
    dz = (position(slices[-1]) - position(slices[0])) / (len(slices) - 1)
    dy, dx = (float(v) for v in slices[0].PixelSpacing)  # between rows, then columns
    return hu, (dx, dy, dz)


def write_series(folder, hu, spacing, intercept=-1024):
    """Writes `hu` ([z, y, x], Hounsfield units) as an uncompressed CT series, one file
    per slice, storing hu - intercept; spacing is (x, y, z) in millimetres."""
    from pydicom.dataset import Dataset, FileMetaDataset
    from pydicom.uid import CTImageStorage, ExplicitVRLittleEndian, generate_uid

    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    series, study, frame = generate_uid(), generate_uid(), generate_uid()
    # Shuffled, so that only the positions give the order.
    for z in numpy.random.default_rng(1).permutation(len(hu)):
        meta = FileMetaDataset()
        meta.MediaStorageSOPClassUID = CTImageStorage
        meta.MediaStorageSOPInstanceUID = generate_uid()
        meta.TransferSyntaxUID = ExplicitVRLittleEndian
        ds = Dataset()
        ds.file_meta = meta
        ds.preamble = b"\0" * 128
        ds.is_little_endian, ds.is_implicit_VR = True, False
        ds.SOPClassUID, ds.SOPInstanceUID = CTImageStorage, meta.MediaStorageSOPInstanceUID
        ds.StudyInstanceUID, ds.SeriesInstanceUID = study, series
        ds.FrameOfReferenceUID = frame
        ds.Modality, ds.PatientName, ds.PatientID = "CT", "Phantom^CT", "0"
        ds.InstanceNumber = int(z) + 1
        ds.ImageOrientationPatient = [1, 0, 0, 0, 1, 0]
        ds.ImagePositionPatient = [0, 0, float(z) * spacing[2]]
        ds.PixelSpacing = [spacing[1], spacing[0]]
        ds.SliceThickness = spacing[2]
        ds.Rows, ds.Columns = hu.shape[1], hu.shape[2]
        ds.SamplesPerPixel, ds.PhotometricInterpretation = 1, "MONOCHROME2"
        ds.BitsAllocated, ds.BitsStored, ds.HighBit, ds.PixelRepresentation = 16, 16, 15, 1
        ds.RescaleSlope, ds.RescaleIntercept, ds.RescaleType = 1, intercept, "HU"
        ds.PixelData = (hu[z].astype(numpy.int32) - intercept).astype("<i2").tobytes()
        ds.save_as(folder / f"IM{int(z) * 7 % len(hu):04d}.dcm", write_like_original=False)


def phantom_series(folder, n=96):
    """The CT-like phantom (0..255) as Hounsfield units, -1000 (air) to about 1500."""
    ct = numpy.asarray(volvis.builtin("ct-like", n)).astype(numpy.int16)
    write_series(folder, ct * 10 - 1000, spacing=(0.8, 0.8, 1.0))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", nargs="?", help="a folder holding one DICOM series")
    parser.add_argument("-o", "--output", default="mip-composite.png")
    parser.add_argument("--size", type=int, default=256)
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as scratch:
        folder = args.folder
        if folder is None:
            folder = pathlib.Path(scratch) / "series"
            phantom_series(folder)
        hu, spacing = read_series(folder)
    volume = volvis.Volume(hu, spacing=spacing)  # no copy: hu is C-contiguous int16
    print(f"{volume}: {volume.range[0]:.0f} to {volume.range[1]:.0f} HU")

    view = dict(azimuth=30, elevation=20, size=args.size)
    mip = volvis.render(volume, mode="mip", **view)
    composite = volvis.render(volume, mode="composite", tf="ct-bone", shading="phong",
                              **view)
    side_by_side = numpy.hstack([numpy.asarray(mip), numpy.asarray(composite)])

    from PIL import Image

    Image.fromarray(side_by_side).save(args.output)
    print(f"wrote {args.output}: MIP {mip.stats['milliseconds']:.1f} ms, "
          f"compositing {composite.stats['milliseconds']:.1f} ms")


if __name__ == "__main__":
    main()
