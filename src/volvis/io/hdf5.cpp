#include "volvis/io/hdf5.h"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <vector>

#include "volvis/io/header_fields.h"
#include "volvis/io/stored_values.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

constexpr char kSignature[] = "\x89HDF\r\n\x1a\n";
constexpr const char* kBigDataViewerLevel = "/t00000/s00/0/cells";
constexpr const char* kImarisChannel = "/DataSet/ResolutionLevel 0/TimePoint 0/Channel 0";
constexpr const char* kImarisImage = "/DataSetInfo/Image";

// An HDF5 identifier, closed by `close` when it goes.
class Handle {
  public:
    Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    ~Handle() {
        if (id_ >= 0) close_(id_);
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    hid_t get() const { return id_; }
    bool valid() const { return id_ >= 0; }

  private:
    hid_t id_;
    herr_t (*close_)(hid_t);
};

struct DatasetPath {
    std::string file, dataset;  // dataset empty: the default of the file
};

bool is_regular_file(const std::string& path) {
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

DatasetPath split(const std::string& path) {
    if (!is_regular_file(path))
        for (std::size_t at = path.find(":/"); at != std::string::npos;
             at = path.find(":/", at + 1))
            if (is_regular_file(path.substr(0, at)))
                return {path.substr(0, at), path.substr(at + 1)};
    return {path, ""};
}

// True if every group on the way to `name` and `name` itself exist.
bool object_exists(hid_t file, const std::string& name) {
    for (std::size_t at = name.find('/', 1);; at = name.find('/', at + 1)) {
        std::string prefix = name.substr(0, at);
        if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
        if (at == std::string::npos) return true;
    }
}

// The datasets of the file with 3 dimensions, for a file given without a dataset.
herr_t collect_dataset(hid_t, const char* name, const H5O_info_t* info, void* data) {
    if (info->type != H5O_TYPE_DATASET) return 0;
    auto* names = static_cast<std::vector<std::string>*>(data);
    names->push_back(str_cat("/", name));
    return 0;
}

std::string default_dataset(const std::string& path, hid_t file) {
    for (const std::string& name :
         {std::string(kBigDataViewerLevel), str_cat(kImarisChannel, "/Data")})
        if (object_exists(file, name)) return name;
    std::vector<std::string> names;
    if (H5Ovisit(file, H5_INDEX_NAME, H5_ITER_NATIVE, collect_dataset, &names) < 0)
        throw Error(path, "cannot list the datasets of the file");
    if (names.size() == 1) return names[0];
    if (names.empty()) throw Error(path, "holds no dataset");
    std::string listed;
    for (std::size_t i = 0; i < std::min<std::size_t>(names.size(), 4); ++i)
        listed += str_cat(i ? ", " : "", quoted_excerpt(names[i]));
    throw Error(path,
                str_cat("holds ", names.size(), " datasets (", listed,
                        names.size() > 4 ? ", ..." : "", "); name one as FILE:/PATH"));
}

StoredType stored_type(const std::string& path, hid_t type) {
    std::size_t size = H5Tget_size(type);
    switch (H5Tget_class(type)) {
        case H5T_INTEGER: {
            bool is_signed = H5Tget_sign(type) == H5T_SGN_2;
            switch (size) {
                case 1:
                    return is_signed ? StoredType::Int8 : StoredType::UInt8;
                case 2:
                    return is_signed ? StoredType::Int16 : StoredType::UInt16;
                case 4:
                    return is_signed ? StoredType::Int32 : StoredType::UInt32;
                case 8:
                    return is_signed ? StoredType::Int64 : StoredType::UInt64;
            }
            break;
        }
        case H5T_FLOAT:
            if (size == 4) return StoredType::Float32;
            if (size == 8) return StoredType::Float64;
            break;
        default:
            break;
    }
    throw Error(path, str_cat("element type of ", size,
                              " bytes is not read (integers and floats only)"));
}

hid_t memory_type(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return H5T_NATIVE_UINT8;
        case VoxelType::UInt16:
            return H5T_NATIVE_UINT16;
        case VoxelType::Int16:
            return H5T_NATIVE_INT16;
        case VoxelType::Float32:
            break;
    }
    return H5T_NATIVE_FLOAT;
}

// An Imaris attribute: a number written as an array of one-character strings.
std::optional<double> imaris_number(hid_t object, const char* name) {
    if (H5Aexists(object, name) <= 0) return std::nullopt;
    Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
    if (!attribute.valid()) return std::nullopt;
    Handle type(H5Aget_type(attribute.get()), H5Tclose);
    Handle space(H5Aget_space(attribute.get()), H5Sclose);
    hssize_t count = H5Sget_simple_extent_npoints(space.get());
    if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING ||
        H5Tis_variable_str(type.get()) || count < 1 || count > 64)
        return std::nullopt;
    std::string text(std::size_t(count) * H5Tget_size(type.get()), '\0');
    if (H5Aread(attribute.get(), type.get(), text.data()) < 0) return std::nullopt;
    text.erase(std::find(text.begin(), text.end(), '\0'), text.end());
    return parse_double(trim(text));
}

}  // namespace

bool sniff_hdf5(std::span<const std::byte> head, std::uint64_t) {
    return head.size() >= 8 && std::memcmp(head.data(), kSignature, 8) == 0;
}

bool is_hdf5_dataset_path(const std::string& path) {
    return !split(path).dataset.empty();
}

Volume read_hdf5(const std::string& path, const ReadOptions& options, FileList* files) {
    DatasetPath where = split(path);
    note_read(files, where.file);
    file_size(where.file);                        // a clear message for a missing file
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the library would print its errors
    Handle file(H5Fopen(where.file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) throw Error(path, "not an HDF5 file, or a damaged one");
    if (where.dataset.empty()) where.dataset = default_dataset(path, file.get());
    if (!object_exists(file.get(), where.dataset))
        throw Error(path, str_cat("no dataset ", quoted_excerpt(where.dataset)));
    Handle dataset(H5Dopen2(file.get(), where.dataset.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.valid())
        throw Error(path, str_cat(quoted_excerpt(where.dataset), " is not a dataset"));
    Handle type(H5Dget_type(dataset.get()), H5Tclose);
    Handle space(H5Dget_space(dataset.get()), H5Sclose);
    if (!type.valid() || !space.valid())
        throw Error(path, "cannot read the dataset's type and shape");
    StoredType stored = stored_type(path, type.get());
    int rank = H5Sget_simple_extent_ndims(space.get());
    std::vector<hsize_t> shape(std::size_t(std::max(rank, 0)));
    if (rank < 3 || rank > 32 ||
        H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr) != rank ||
        !std::all_of(shape.begin(), shape.end() - 3, [](hsize_t n) { return n == 1; }))
        throw Error(path, str_cat("dataset ", quoted_excerpt(where.dataset), " has ",
                                  rank, " dimensions; 3 are read (or more of size 1)"));
    // x, y, z: the last three dimensions, reversed.
    std::int64_t dims[3];
    for (int axis = 0; axis < 3; ++axis)
        dims[axis] = std::int64_t(
            std::min<hsize_t>(shape[std::size_t(rank - 1 - axis)], hsize_t(INT64_MAX)));

    Vec3f spacing{1.f, 1.f, 1.f};
    if (where.dataset == str_cat(kImarisChannel, "/Data")) {
        Handle channel(H5Gopen2(file.get(), kImarisChannel, H5P_DEFAULT), H5Gclose);
        const char* sizes[3] = {"ImageSizeX", "ImageSizeY", "ImageSizeZ"};
        for (int axis = 0; axis < 3 && channel.valid(); ++axis)
            if (std::optional<double> n = imaris_number(channel.get(), sizes[axis]))
                if (*n >= 1 && *n <= double(dims[axis])) dims[axis] = std::int64_t(*n);
        if (object_exists(file.get(), kImarisImage)) {
            Handle image(H5Gopen2(file.get(), kImarisImage, H5P_DEFAULT), H5Gclose);
            float s[3];
            for (int axis = 0; axis < 3; ++axis) {
                std::optional<double> lo =
                    imaris_number(image.get(), str_cat("ExtMin", axis).c_str());
                std::optional<double> hi =
                    imaris_number(image.get(), str_cat("ExtMax", axis).c_str());
                double step = lo && hi ? (*hi - *lo) / double(dims[axis]) : 1.0;
                s[axis] = std::isfinite(step) && float(std::abs(step)) > 0.f
                              ? float(std::abs(step))
                              : 1.f;
            }
            spacing = {s[0], s[1], s[2]};
        }
    }

    Volume volume =
        allocate_stored_volume(path, dims[0], dims[1], dims[2], stored, options);
    std::vector<hsize_t> start(shape.size(), 0), count(shape.size(), 1);
    for (int axis = 0; axis < 3; ++axis)
        count[std::size_t(rank - 1 - axis)] = hsize_t(dims[axis]);
    const hsize_t memory_shape[3] = {hsize_t(dims[2]), hsize_t(dims[1]),
                                     hsize_t(dims[0])};
    Handle memory_space(H5Screate_simple(3, memory_shape, nullptr), H5Sclose);
    if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr,
                            count.data(), nullptr) < 0 ||
        H5Dread(dataset.get(), memory_type(volume.type()), memory_space.get(),
                space.get(), H5P_DEFAULT, volume.bytes().data()) < 0)
        throw Error(path, str_cat("cannot read dataset ", quoted_excerpt(where.dataset),
                                  " (truncated, damaged, or compressed with a filter "
                                  "this HDF5 library lacks)"));
    volume.update_range();
    volume.set_spacing(spacing);
    return volume;
}

}  // namespace volvis::io
