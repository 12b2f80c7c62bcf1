// NRRD (teem's "nearly raw raster data", NRRD0001..NRRD0005): a text header followed by
// the voxels (attached, .nrrd) or pointing at a separate data file (detached, .nhdr).
//
// Read: encodings raw and gzip/gz (the data may be a gzip or a zlib stream); types uchar,
// ushort, short and float under their NRRD aliases; "dimension: 3", or "dimension: 4"
// whose first axis has size 1 (a one-component vector axis, as some tools always write);
// spacing from "space directions" (the length of each vector) or "spacings", 1 where
// unknown; "line skip"; "byte skip" (including -1, data at the end of the file) for raw
// data only; "data file" as one file, absolute or relative to the header's folder.
// Comments and key:=value pairs are ignored, as are the standard fields that carry
// nothing a Volume holds. Unknown fields and lines that are not "field: value" are
// errors, and raw data must be exactly as long as the header promises.
//
// Write: ".nrrd" gives an attached header; ".nhdr" a detached one beside NAME.raw
// (NAME.raw.gz when compressed). Little-endian voxels, raw or gzip per
// WriteOptions::gzip, and "spacings" printed so that they read back to the same floats.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

bool sniff_nrrd(std::span<const std::byte> head, std::uint64_t file_size);
Volume read_nrrd(const std::string& path, const ReadOptions& options,
                 FileList* files = nullptr);
void write_nrrd(const Volume& volume, const std::string& path,
                const WriteOptions& options);
// `path`, and for .nhdr its data file first.
FileList nrrd_output_files(const std::string& path, const WriteOptions& options);

}  // namespace volvis::io
