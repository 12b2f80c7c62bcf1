// VTK XML image data (.vti), as vtkXMLImageDataWriter writes it and ParaView saves it:
// a <VTKFile type="ImageData"> whose <ImageData> gives WholeExtent, Origin, Spacing and
// Direction, with one <Piece> whose <PointData> holds the scalars as a <DataArray>.
//
// Read: a DataArray of one component (the one PointData names as Scalars, else the
// first) of type Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32 or
// Float64 (the four voxel types kept, the others float32, as NIfTI's), in either
// byte_order, with format "ascii" (numbers as text), "binary" (base64 inline) or
// "appended" (at its offset in <AppendedData>, encoding "raw" or "base64"). Binary data
// starts with a header of header_type UInt32 (the default) or UInt64 words: the byte
// count, or, with compressor="vtkZLibDataCompressor", the vtkZLibDataCompressor block
// table (block count, block size, size of a partial last block or 0, then each block's
// compressed size) followed by the zlib blocks. One piece covering WholeExtent only.
// A negative Spacing is taken as its size. Origin and Direction are checked (three and
// nine numbers) but not kept: a Volume has neither, and the voxels stay in file order, x
// fastest. Inline data is decoded from the file's text held in memory beside the volume.
//
// Write: raw appended data with UInt64 headers, little-endian; zlib-compressed blocks of
// 32 KiB when WriteOptions::gzip is set. Origin 0, Direction the identity.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

// True for an XML file whose first element, within the first bytes, is
// <VTKFile type="ImageData".
bool sniff_vti(std::span<const std::byte> head, std::uint64_t file_size);
Volume read_vti(const std::string& path, const ReadOptions& options,
                FileList* files = nullptr);
void write_vti(const Volume& volume, const std::string& path,
               const WriteOptions& options);
FileList vti_output_files(const std::string& path, const WriteOptions& options);

}  // namespace volvis::io
