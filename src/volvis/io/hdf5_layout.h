// What the HDF5 reader (hdf5.cpp) makes of a path and of what the HDF5 library says of a
// file, apart from the library so that it can be fuzzed in-process: FILE:/DATASET names,
// the dataset of a file given without one (a BigDataViewer or Imaris file's full
// resolution, or the only dataset), the shape and element type a volume needs, and an
// Imaris file's image size and extent. The child process that runs the library calls
// these between its calls to the library.
#pragma once

#include <hdf5.h>

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volvis/io/hdf5_reply.h"

namespace volvis::io {

// The Imaris channel whose dataset Data is a file's full resolution, and the group of
// its image's extent.
inline constexpr const char* kImarisChannel =
    "/DataSet/ResolutionLevel 0/TimePoint 0/Channel 0";
inline constexpr const char* kImarisImage = "/DataSetInfo/Image";

struct Hdf5Path {
    std::string file, dataset;  // dataset empty: the default of the file
};

// FILE:/DATASET split at the first ":/" whose left side `is_file` says is a file; all of
// `path` is the file if it is one itself or no ":/" splits it so.
Hdf5Path split_hdf5_path(const std::string& path,
                         const std::function<bool(const std::string&)>& is_file);

// The dataset to read from the file `path` given without one, from the names of all its
// datasets ("/a/b"): a BigDataViewer file's /t00000/s00/0/cells, an Imaris file's
// kImarisChannel/Data, or the only one; else throws Error naming the first few.
std::string default_hdf5_dataset(const std::string& path,
                                 const std::vector<std::string>& datasets);

// Throws Error naming `path` unless the dataset `name` of shape `shape` (slowest
// dimension first, as the library gives it) is a volume: 3 dimensions, or more of which
// the leading ones are 1.
void check_hdf5_shape(const std::string& path, const std::string& name,
                      std::span<const hsize_t> shape);

// The element type of a dataset whose type has `type_class`, `size` bytes and `sign`:
// integers and floats of 1 to 8 bytes, else throws Error naming `path`.
StoredType hdf5_stored_type(const std::string& path, H5T_class_t type_class,
                            std::size_t size, H5T_sign_t sign);

// The dataset `name` of a shape that passed check_hdf5_shape(), as a volume: x, y, z the
// last three dimensions reversed, spacing 1.
Hdf5Dataset hdf5_dataset(const std::string& name, std::span<const hsize_t> shape,
                         StoredType stored);

// The number an Imaris attribute holds as an array of one-character strings: its text,
// up to the first NUL, with blanks around it; nullopt if that is not a number.
std::optional<double> parse_imaris_number(std::string_view text);

// What an Imaris file says of its image, each nullopt where the attribute is missing or
// not a number: the channel's ImageSizeX/Y/Z and kImarisImage's ExtMin0..2 and
// ExtMax0..2.
struct ImarisImage {
    std::optional<double> size[3], extent_min[3], extent_max[3];
};

// Cuts `dataset` to the image's size (the dataset is padded to whole chunks) where that
// is from 1 to the dataset's size, and sets its spacing to the extent over the size
// where that is a positive float.
void apply_imaris_image(const ImarisImage& image, Hdf5Dataset& dataset);

}  // namespace volvis::io
