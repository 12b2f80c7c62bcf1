// Voreen .dat headers: "Key: value" text lines next to a headerless data file.
//   ObjectFileName: walnut.raw      (relative names are resolved against the .dat's
//   folder) Resolution:     128 96 114 SliceThickness: 1 1 1           (the spacing;
//   optional, default 1 1 1) Format:         UCHAR | USHORT | SHORT | FLOAT
// ObjectModel, if present, must be I (scalar intensities); other keys are ignored. The
// data is little-endian.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

bool sniff_voreen_dat(std::span<const std::byte> head, std::uint64_t file_size);
Volume read_voreen_dat(const std::string& path, const ReadOptions& options,
                       FileList* files = nullptr);
// Writes the header `path` and the data file beside it with the same name and .raw.
void write_voreen_dat(const Volume& volume, const std::string& path,
                      const WriteOptions& options);
// The data file NAME.raw and the header NAME.dat.
FileList voreen_dat_output_files(const std::string& path, const WriteOptions& options);

// Writes the voxels (little-endian) to `raw_path` and a header naming it to `dat_path`;
// both files appear only once both are complete. Refuses to replace an existing
// `dat_path` that is not a Voreen header, so that writing x.raw never overwrites another
// format's x.dat.
void write_voreen_pair(const Volume& volume, const std::string& dat_path,
                       const std::string& raw_path);

}  // namespace volvis::io
