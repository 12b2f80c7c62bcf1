#include "volvis/io/stored_values.h"

#include <algorithm>
#include <cmath>
#include <istream>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

#include "volvis/io/header_fields.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"
#include "volvis/util/progress.h"

namespace volvis::io {

std::size_t stored_size(StoredType type) {
    return visit_stored_type(type, [](auto zero) { return sizeof zero; });
}

std::string_view to_string(StoredType type) {
    switch (type) {
        case StoredType::Int8:
            return "int8";
        case StoredType::UInt8:
            return "uint8";
        case StoredType::Int16:
            return "int16";
        case StoredType::UInt16:
            return "uint16";
        case StoredType::Int32:
            return "int32";
        case StoredType::UInt32:
            return "uint32";
        case StoredType::Int64:
            return "int64";
        case StoredType::UInt64:
            return "uint64";
        case StoredType::Float32:
            return "float32";
        case StoredType::Float64:
            break;
    }
    return "float64";
}

VoxelType kept_voxel_type(StoredType type) {
    switch (type) {
        case StoredType::UInt8:
            return VoxelType::UInt8;
        case StoredType::Int16:
            return VoxelType::Int16;
        case StoredType::UInt16:
            return VoxelType::UInt16;
        default:
            return VoxelType::Float32;
    }
}

bool kept_as_is(StoredType type) {
    return type == StoredType::Float32 || kept_voxel_type(type) != VoxelType::Float32;
}

Volume allocate_stored_volume(const std::string& path, std::int64_t dx, std::int64_t dy,
                              std::int64_t dz, StoredType type,
                              const ReadOptions& options) {
    return allocate_volume(path, dx, dy, dz, kept_voxel_type(type), options);
}

void store_values(std::span<std::byte> values, StoredType type, ByteOrder order,
                  Volume& volume, std::size_t first) {
    to_native_order(values, stored_size(type), order);
    visit_stored_type(type, [&](auto zero) {
        using T = decltype(zero);
        std::span<const T> typed(reinterpret_cast<const T*>(values.data()),
                                 values.size() / sizeof(T));
        copy_rescaled(typed, Rescale{}, volume, first);
    });
}

void read_stored_values(std::istream& in, const std::string& path, StoredType type,
                        ByteOrder order, Volume& volume) {
    if (kept_as_is(type)) return read_voxels(in, path, volume, order);
    const std::size_t size = stored_size(type);
    const std::uint64_t bytes = std::uint64_t(volume.voxel_count()) * size;
    Progress progress("reading", bytes);
    std::vector<std::byte> chunk(kVoxelChunkBytes);
    for (std::size_t first = 0; first < volume.voxel_count();) {
        std::size_t n = std::min(chunk.size() / size, volume.voxel_count() - first);
        in.read(reinterpret_cast<char*>(chunk.data()), std::streamsize(n * size));
        auto got = std::uint64_t(in.gcount());
        if (got != n * size)
            throw Error(path,
                        str_cat("truncated: expected ", bytes,
                                " bytes of voxel data, found ", first * size + got));
        store_values(std::span(chunk.data(), n * size), type, order, volume, first);
        progress.advance(n * size);
        first += n;
    }
    volume.update_range();
}

void read_text_values(std::istream& in, const std::string& path, StoredType type,
                      Volume& volume, Rescale rescale) {
    visit_stored_type(type, [&](auto zero) {
        using T = decltype(zero);
        std::vector<double> chunk(kVoxelChunkBytes / sizeof(double));
        std::string word;
        for (std::size_t first = 0; first < volume.voxel_count();) {
            std::size_t n = std::min(chunk.size(), volume.voxel_count() - first);
            for (std::size_t i = 0; i < n; ++i) {
                if (!(in >> word))
                    throw Error(path, str_cat("truncated: ", first + i, " of ",
                                              volume.voxel_count(), " values found"));
                std::optional<double> value = parse_double(word);
                if (!value)
                    throw Error(path, str_cat("value ", quoted_excerpt(word),
                                              " is not a number"));
                *value = rescale(*value);
                if constexpr (std::is_integral_v<T>) *value = std::nearbyint(*value);
                // Converting a value the integer type cannot hold would be undefined.
                if constexpr (std::is_integral_v<T>)
                    if (!(*value >= double(std::numeric_limits<T>::lowest()) &&
                          *value < double(std::numeric_limits<T>::max()) + 1.0))
                        throw Error(path, str_cat("value ", quoted_excerpt(word),
                                                  " lies outside the range of ",
                                                  to_string(type)));
                chunk[i] = double(T(*value));
            }
            copy_rescaled(std::span<const double>(chunk.data(), n), Rescale{}, volume,
                          first);
            first += n;
        }
    });
    volume.update_range();
}

}  // namespace volvis::io
