// MetaImage (ITK's MetaIO): "Key = Value" header lines ending with ElementDataFile,
// either beside the data (.mhd) or followed by it in the same file (.mha, ElementDataFile
// = LOCAL).
//
// Read: ObjectType = Image (when given), NDims = 3, DimSize, ElementSpacing (else
// ElementSize, else 1), ElementType MET_UCHAR/MET_USHORT/MET_SHORT/MET_FLOAT,
// ElementByteOrderMSB or BinaryDataByteOrderMSB, HeaderSize (-1: the data is at the end
// of the file; uncompressed data only), ElementNumberOfChannels = 1, BinaryData = True,
// and CompressedData = True with an optional CompressedDataSize (a zlib or gzip stream).
// ElementDataFile is LOCAL or one file, absolute or relative to the header's folder.
// Other keys are ignored, as MetaIO does; lines that are not "Key = Value" are errors,
// and uncompressed data must be exactly as long as the header promises.
//
// Write: ".mha" with LOCAL data; ".mhd" beside NAME.raw (NAME.zraw when compressed).
// Little-endian voxels, zlib-compressed when WriteOptions::gzip is set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

bool sniff_metaimage(std::span<const std::byte> head, std::uint64_t file_size);
Volume read_metaimage(const std::string& path, const ReadOptions& options,
                      FileList* files = nullptr);
void write_metaimage(const Volume& volume, const std::string& path,
                     const WriteOptions& options);
// `path`, and for .mhd its data file first.
FileList metaimage_output_files(const std::string& path, const WriteOptions& options);

}  // namespace volvis::io
