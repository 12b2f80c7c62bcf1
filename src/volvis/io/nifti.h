// NIfTI-1 and NIfTI-2 (.nii, .nii.gz, .hdr/.img pairs; Analyze 7.5 pairs too) through
// the NIfTI reference library.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

// True for a NIfTI-1 (sizeof_hdr 348, magic "n+1"/"ni1") or NIfTI-2 (540, "n+2"/"ni2")
// header in either byte order. Compressed files are recognised by extension.
bool sniff_nifti(std::span<const std::byte> head, std::uint64_t file_size);

// Reads the first 3D volume (later volumes of 4D and higher files are skipped, with a
// note on stderr). uint8, int16, uint16 and float32 voxels keep their type; other integer
// and float64 voxels become float32; complex, RGB and bit voxels are refused. A nonzero
// scl_slope is applied, giving int16 when the results are integers that fit and float32
// otherwise. The spacing is pixdim[1..3] in millimetres. The orientation is the sform's
// where sform_code > 0, else the qform's where qform_code > 0 (in LPS, a patient's
// frame), else none; the voxels stay in file order.
// The header and the image file (one file for .nii) go to `files`.
Volume read_nifti(const std::string& path, const ReadOptions& options,
                  FileList* files = nullptr);

// Writes a NIfTI-1 file, .nii or (by its name) .nii.gz: the volume's voxel type, pixdim
// the spacing in mm, scl_slope 1, and for a volume in a patient's frame the orientation
// as sform and qform (codes 1, scanner anatomical; srow and quaternion parameters are
// floats in NIfTI-1); otherwise codes 0. Throws Error for a .hdr/.img name or a volume
// larger than 32767 voxels along an axis.
void write_nifti(const Volume& volume, const std::string& path,
                 const WriteOptions& options);
FileList nifti_output_files(const std::string& path, const WriteOptions& options);

}  // namespace volvis::io
