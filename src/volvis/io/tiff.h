// TIFF stacks: the pages of a multi-page TIFF, or a folder of single-page TIFFs ordered
// by the number in their names, read as the slices of a volume.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

// True for the TIFF and BigTIFF signatures, in either byte order ("II*", "MM*", ...).
bool sniff_tiff(std::span<const std::byte> head, std::uint64_t file_size);
// True if the folder holds a .tif or .tiff file.
bool sniff_tiff_folder(const std::string& folder);

// Reads a multi-page TIFF, or a folder of numbered single-page TIFFs in the order of the
// last number in each file name (slice2.tif before slice10.tif). Pages are greyscale,
// 8 to 64-bit integers or 32 or 64-bit floats, in any compression libtiff decodes,
// striped or tiled, and must all share size and type; reduced-resolution pages are
// skipped. The spacing of a multi-page file comes from its ImageJ or OME-XML description,
// else it is 1 x 1 x 1; ImageJ and OME hyperstacks (several channels or time points) are
// refused unless options.channel and options.time pick one of their volumes. Element
// types are converted as voxel_conversion.h says.
Volume read_tiff(const std::string& path, const ReadOptions& options,
                 FileList* files = nullptr);

}  // namespace volvis::io
