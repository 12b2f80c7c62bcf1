#!/usr/bin/env bash
# Wall time of `volvis info` on one generated CT series, SLICES slices (200) of 512x512
# int16 written by pydicom, once uncompressed and once compressed to JPEG-LS by gdcmconv
# (libgdcm-tools), for volvis and optionally a BASELINE volvis, in turns. Prints per
# executable the median seconds over ROUNDS runs (5) of each series, the cost of decoding
# per slice ((JPEG-LS - uncompressed) / SLICES) and the ratio JPEG-LS / uncompressed.
# Usage: bench/dicom_decoding.sh [VOLVIS [BASELINE]]
set -euo pipefail
volvis=$(realpath "${1:-build/volvis}")
baseline=${2:+$(realpath "$2")}
rounds=${ROUNDS:-5}
slices=${SLICES:-200}
scratch=$(mktemp -d "${TMPDIR:-/tmp}/volvis-dicom.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
cd "$scratch"

/usr/bin/python3 - "$slices" <<'PY'
import pathlib, sys
import numpy
from pydicom.dataset import Dataset, FileMetaDataset
from pydicom.uid import CTImageStorage, ExplicitVRLittleEndian, generate_uid

slices = int(sys.argv[1])
folder = pathlib.Path("plain")
folder.mkdir()
series, study = generate_uid(), generate_uid()
y, x = numpy.mgrid[-256:256, -256:256]
for z in range(slices):
    # A disc of soft tissue with a smooth gradient and noise: CT-like entropy.
    r = numpy.hypot(x, y)
    rng = numpy.random.default_rng(z)
    hu = numpy.where(r < 200, 40 + (r / 4).astype(int) + rng.integers(-20, 20, r.shape), -1000)
    meta = FileMetaDataset()
    meta.MediaStorageSOPClassUID = CTImageStorage
    meta.MediaStorageSOPInstanceUID = generate_uid()
    meta.TransferSyntaxUID = ExplicitVRLittleEndian
    ds = Dataset()
    ds.file_meta, ds.preamble = meta, b"\0" * 128
    ds.is_little_endian, ds.is_implicit_VR = True, False
    ds.SOPClassUID, ds.SOPInstanceUID = CTImageStorage, meta.MediaStorageSOPInstanceUID
    ds.StudyInstanceUID, ds.SeriesInstanceUID, ds.Modality = study, series, "CT"
    ds.ImageOrientationPatient, ds.ImagePositionPatient = [1, 0, 0, 0, 1, 0], [0, 0, z]
    ds.PixelSpacing, ds.Rows, ds.Columns = [0.7, 0.7], 512, 512
    ds.SamplesPerPixel, ds.PhotometricInterpretation = 1, "MONOCHROME2"
    ds.BitsAllocated, ds.BitsStored, ds.HighBit, ds.PixelRepresentation = 16, 16, 15, 1
    ds.PixelData = hu.astype("<i2").tobytes()
    ds.save_as(folder / f"{z:04d}.dcm", write_like_original=False)
PY
mkdir jpegls
for file in plain/*.dcm; do gdcmconv --jpegls "$file" "jpegls/${file#plain/}"; done

median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }

exes=("$volvis")
[[ -n $baseline ]] && exes=("$baseline" "$volvis")
for round in $(seq "$rounds"); do
  for i in "${!exes[@]}"; do
    for series in plain jpegls; do
      /usr/bin/time -f '%e' -o usage "${exes[$i]}" info "$series" >/dev/null
      cat usage >>"seconds.$i.$series"
    done
  done
done
for i in "${!exes[@]}"; do
  plain=$(median <"seconds.$i.plain")
  jpegls=$(median <"seconds.$i.jpegls")
  awk -v e="${exes[$i]}" -v p="$plain" -v j="$jpegls" -v n="$slices" 'BEGIN {
    printf "%-40s uncompressed %6.2f s  JPEG-LS %6.2f s  decoding %5.1f ms/slice  %.1fx\n",
      e, p, j, 1000 * (j - p) / n, j / p }'
done
