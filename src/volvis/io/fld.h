// AVS field files (.fld), the format of the classic VolVis course volumes: an ASCII
// header of key=value lines ending in two form feeds, followed by the raw voxels, x
// fastest.
//
// Read: ndim=3, dim1..dim3, optional nspace=3, veclen=1 and field=uniform,
// data=byte|short| float (the AVS type names; short and float little-endian, as the
// course files were written), optional min_ext/max_ext giving the spacing (max_ext -
// min_ext) / (dim - 1) per axis. Other keys are ignored; external data ("variable 1
// file=...") is refused. "unsigned short" is not an AVS type and is refused rather than
// guessed at.
//
// Write: uint8 as byte, int16 as short, float32 as float. AVS has no unsigned 16-bit
// type, so uint16 is written as short when every value fits (<= 32767, the same bytes)
// and refused otherwise; it reads back as int16 with identical values. An axis of one
// voxel has no extent, so its spacing reads back as 1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

bool sniff_fld(std::span<const std::byte> head, std::uint64_t file_size);
Volume read_fld(const std::string& path, const ReadOptions& options,
                FileList* files = nullptr);
void write_fld(const Volume& volume, const std::string& path,
               const WriteOptions& options);
FileList fld_output_files(const std::string& path, const WriteOptions& options);

}  // namespace volvis::io
