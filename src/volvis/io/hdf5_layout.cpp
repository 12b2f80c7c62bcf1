#include "volvis/io/hdf5_layout.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>

#include "volvis/io/header_fields.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

constexpr const char* kBigDataViewerLevel = "/t00000/s00/0/cells";

}  // namespace

Hdf5Path split_hdf5_path(const std::string& path,
                         const std::function<bool(const std::string&)>& is_file) {
    if (!is_file(path))
        for (std::size_t at = path.find(":/"); at != std::string::npos;
             at = path.find(":/", at + 1))
            if (is_file(path.substr(0, at)))
                return {path.substr(0, at), path.substr(at + 1)};
    return {path, ""};
}

std::string default_hdf5_dataset(const std::string& path,
                                 const std::vector<std::string>& datasets) {
    for (const std::string& level :
         {std::string(kBigDataViewerLevel), str_cat(kImarisChannel, "/Data")})
        if (std::find(datasets.begin(), datasets.end(), level) != datasets.end())
            return level;
    if (datasets.size() == 1) return datasets[0];
    if (datasets.empty()) throw Error(path, "holds no dataset");
    std::string listed;
    for (std::size_t i = 0; i < std::min<std::size_t>(datasets.size(), 4); ++i)
        listed += str_cat(i ? ", " : "", quoted_excerpt(datasets[i]));
    throw Error(path,
                str_cat("holds ", datasets.size(), " datasets (", listed,
                        datasets.size() > 4 ? ", ..." : "", "); name one as FILE:/PATH"));
}

void check_hdf5_shape(const std::string& path, const std::string& name,
                      std::span<const hsize_t> shape) {
    if (shape.size() < 3 ||
        !std::all_of(shape.begin(), shape.end() - 3, [](hsize_t n) { return n == 1; }))
        throw Error(path, str_cat("dataset ", quoted_excerpt(name), " has ", shape.size(),
                                  " dimensions; 3 are read (or more of size 1)"));
}

StoredType hdf5_stored_type(const std::string& path, H5T_class_t type_class,
                            std::size_t size, H5T_sign_t sign) {
    const bool is_signed = sign == H5T_SGN_2;
    switch (type_class) {
        case H5T_INTEGER:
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

Hdf5Dataset hdf5_dataset(const std::string& name, std::span<const hsize_t> shape,
                         StoredType stored) {
    Hdf5Dataset dataset;
    dataset.name = name;
    dataset.stored = stored;
    for (std::size_t axis = 0; axis < 3; ++axis)
        dataset.dims[axis] = std::int64_t(
            std::min<hsize_t>(shape[shape.size() - 1 - axis], hsize_t(INT64_MAX)));
    return dataset;
}

std::optional<double> parse_imaris_number(std::string_view text) {
    return parse_double(trim(text.substr(0, text.find('\0'))));
}

void apply_imaris_image(const ImarisImage& image, Hdf5Dataset& dataset) {
    for (int axis = 0; axis < 3; ++axis) {
        const std::optional<double>& n = image.size[axis];
        if (n && *n >= 1 && *n <= double(dataset.dims[axis]))
            dataset.dims[axis] = std::int64_t(*n);
    }
    for (int axis = 0; axis < 3; ++axis) {
        const std::optional<double>& lo = image.extent_min[axis];
        const std::optional<double>& hi = image.extent_max[axis];
        const double step =
            lo && hi ? std::abs(*hi - *lo) / double(dataset.dims[axis]) : 1.0;
        // A step beyond a float's range would not convert.
        dataset.spacing[axis] =
            std::isfinite(step) && step >= FLT_MIN && step <= FLT_MAX ? float(step) : 1.f;
    }
}

}  // namespace volvis::io
