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
// otherwise. The spacing is pixdim[1..3] in millimetres; orientation (qform/sform) is not
// applied, the voxels stay in file order.
// The header and the image file (one file for .nii) go to `files`.
Volume read_nifti(const std::string& path, const ReadOptions& options,
                  FileList* files = nullptr);

}  // namespace volvis::io
