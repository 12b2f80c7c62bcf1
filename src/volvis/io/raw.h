// Headerless voxel files (.raw) whose layout the user gives (ReadOptions::raw: dims,
// type, byte order, bytes to skip). The file must hold exactly the header plus the
// voxels, so a wrong layout is caught rather than read as noise.
//
// The writer writes little-endian voxels to NAME.raw and, so that the layout is never
// lost, a Voreen header NAME.dat beside it: reading NAME.dat gives the volume back.
#pragma once

#include <cstdint>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

// Reads `path` with the layout options.raw gives; throws Error if options.raw is unset.
Volume read_raw(const std::string& path, const ReadOptions& options,
                FileList* files = nullptr);
void write_raw(const Volume& volume, const std::string& path,
               const WriteOptions& options);
// NAME.raw and its header NAME.dat.
FileList raw_output_files(const std::string& path, const WriteOptions& options);

// Throws Error ("truncated" if too short) unless a file of `file_size` bytes holds
// exactly `header_bytes` followed by dx*dy*dz voxels of `type`. Shared by the formats
// that put a fixed header before the voxels.
void expect_voxel_bytes(const std::string& path, std::uint64_t file_size,
                        std::uint64_t header_bytes, std::int64_t dx, std::int64_t dy,
                        std::int64_t dz, VoxelType type);
void expect_voxel_bytes(const std::string& path, std::uint64_t file_size,
                        std::uint64_t header_bytes, std::int64_t dx, std::int64_t dy,
                        std::int64_t dz, StoredType type);

}  // namespace volvis::io
