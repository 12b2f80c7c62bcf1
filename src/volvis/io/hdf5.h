// HDF5 files (.h5, .hdf5, .ims) through the HDF5 library: one 3-D dataset, named as
// FILE:/PATH/TO/DATASET ("cells.h5:/volume/raw"), contiguous or chunked and compressed
// with any filter the library has (deflate, shuffle, ...).
//
// Given just the file, the full-resolution level of a BigDataViewer file
// (/t00000/s00/0/cells) or an Imaris file (/DataSet/ResolutionLevel 0/TimePoint 0/
// Channel 0/Data) is read, else the file's only 3-D dataset; a file of several names them
// in its error. Datasets of more dimensions read where the leading ones are 1. The last
// dimension is x (C order, as h5py writes NumPy arrays). Integer and float elements of 1
// to 8 bytes are read: uint8, uint16, int16 and float32 kept, the others converted to
// float32, as NIfTI's are. Imaris datasets are cut to the channel's ImageSizeX/Y/Z (the
// dataset is padded to whole chunks) and take their spacing from the extent of
// /DataSetInfo/Image (ExtMin0..2, ExtMax0..2); a BigDataViewer level 0
// (/tNNNNN/sNN/0/cells) takes its setup's voxel size from the XML beside the file (the
// same stem, naming the file: bdv_xml.h); other datasets have spacing 1. The library runs in
// child processes, since it dies on some damaged files: what the first finds comes back
// as a reply that the parent checks (hdf5_reply.h), the voxels in shared memory, which
// the volume holds. What VolVis makes of the library's answers is in hdf5_layout.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::io {

// True for the HDF5 signature at the start of the file.
bool sniff_hdf5(std::span<const std::byte> head, std::uint64_t file_size);
// True if `path` is FILE:/DATASET, FILE an existing file, and no file has the whole name.
bool is_hdf5_dataset_path(const std::string& path);
// `path` is a file or FILE:/DATASET; `files` gets the file.
Volume read_hdf5(const std::string& path, const ReadOptions& options,
                 FileList* files = nullptr);

}  // namespace volvis::io
