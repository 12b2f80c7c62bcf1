// DICOM: the image files of one series in a folder, stacked in order along the slice
// normal, with the Rescale Slope and Intercept applied (CT in Hounsfield units).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

// True if the file has the DICOM preamble: "DICM" at byte 128.
bool sniff_dicom(std::span<const std::byte> head, std::uint64_t file_size);
// True if a file directly in the folder has the DICOM preamble.
bool sniff_dicom_folder(const std::string& folder);

// Reads a series from `path`, a folder or one file of it. A folder that holds several
// series needs options.series (a Series Instance UID); given a file, its own series is
// read unless options.series names another. Uncompressed and every compressed transfer
// syntax GDCM decodes (JPEG, JPEG-LS, JPEG 2000, RLE) are read; 8-, 16- and 32-bit
// greyscale, signed or not. The voxel type is the stored one converted as
// voxel_conversion.h says when no rescale applies, int16 when the rescaled values are
// integers that fit, float32 otherwise. The frames of a multi-frame file are placed by
// their per-frame positions; where they hold several volumes, options.frame_group picks
// one. Every file of the series goes to `files`.
Volume read_dicom(const std::string& path, const ReadOptions& options,
                  FileList* files = nullptr);

}  // namespace volvis::io
