// TU Wien .dat volumes (the Christmas tree and other Vienna CT scans): three
// little-endian uint16 dimensions X, Y, Z, then X*Y*Z little-endian uint16 voxels and
// nothing else. The format has no magic; the exact size 6 + 2*X*Y*Z identifies it. Read
// only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

bool sniff_tuwien_dat(std::span<const std::byte> head, std::uint64_t file_size);
Volume read_tuwien_dat(const std::string& path, const ReadOptions& options,
                       FileList* files = nullptr);

}  // namespace volvis::io
