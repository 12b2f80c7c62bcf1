// Legacy VTK files (.vtk) holding STRUCTURED_POINTS, as vtkStructuredPointsWriter and
// vtkDataSetWriter write image data: five header lines ("# vtk DataFile Version N",
// a title, ASCII or BINARY, DATASET STRUCTURED_POINTS), the geometry (DIMENSIONS,
// SPACING or ASPECT_RATIO, ORIGIN), then POINT_DATA N, SCALARS NAME TYPE [1] and
// LOOKUP_TABLE NAME (or COLOR_SCALARS NAME 1, as VTK writes unsigned char scalars), each
// on its own line, followed by the values, x fastest.
//
// Read: ASCII (values separated by white space) and BINARY (big-endian, as the format
// is) data of the types char, unsigned_char, short, unsigned_short, int, unsigned_int,
// vtktypeint64, vtktypeuint64, float and double; the four voxel types are kept, the
// others become float32, as NIfTI's do. One component only. The origin is checked but
// not kept: a Volume has none. What follows the first scalars (more arrays, METADATA,
// CELL_DATA) is not read; FIELD data or other attributes before them are refused.
//
// Write: BINARY, version 3.0, the volume's own type (unsigned_char, unsigned_short,
// short, float), origin 0.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

// True for a first line "# vtk DataFile Version".
bool sniff_legacy_vtk(std::span<const std::byte> head, std::uint64_t file_size);
Volume read_legacy_vtk(const std::string& path, const ReadOptions& options,
                       FileList* files = nullptr);
void write_legacy_vtk(const Volume& volume, const std::string& path,
                      const WriteOptions& options);
FileList legacy_vtk_output_files(const std::string& path, const WriteOptions& options);

}  // namespace volvis::io
