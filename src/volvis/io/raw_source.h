// Where the voxels of a volume lie in its files, for the formats that store them
// uncompressed in file order (x fastest): what lets a process read one brick of a
// volume by offsets without reading the rest (distributed rendering).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "volvis/io/volume_io.h"

namespace volvis::io {

struct RawSource {
    // The files that hold the voxels: one, or one per z slice (slice stacks).
    std::vector<std::string> files;
    // The voxels' dims, type, byte order and spacing; header_bytes is where they start
    // in each file.
    RawLayout layout;
    // Where the volume lies, as read_volume() gives it (NRRD and MetaImage headers).
    std::optional<Orientation> orientation = std::nullopt;
};

// The raw source of what read_volume(path, options) reads, with the same checks of the
// headers and file sizes (Error as read_volume() throws it), or nullopt for a volume
// that must be read whole: built-in volumes, folders, and the formats that compress or
// encode their voxels (or store them in another order).
std::optional<RawSource> raw_source(const std::string& path, const ReadOptions& options);

// Per format, beside its reader: the raw source of a file of that format (nullopt where
// this file's voxels are compressed).
std::optional<RawSource> locate_tuwien_dat(const std::string& path,
                                           const ReadOptions& options);
std::optional<RawSource> locate_voreen_dat(const std::string& path,
                                           const ReadOptions& options);
std::optional<RawSource> locate_nrrd(const std::string& path, const ReadOptions& options);
std::optional<RawSource> locate_metaimage(const std::string& path,
                                          const ReadOptions& options);
std::optional<RawSource> locate_fld(const std::string& path, const ReadOptions& options);

}  // namespace volvis::io
