#include "volvis/io/voxel_conversion.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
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
    constexpr std::string_view kNames[] = {"int8",    "uint8",  "int16", "uint16",
                                           "int32",   "uint32", "int64", "uint64",
                                           "float32", "float64"};
    return kNames[int(type)];
}

StoredType parse_stored_type(std::string_view name) {
    struct Alias {
        std::string_view name;
        StoredType type;
    };
    constexpr Alias kAliases[] = {
        {"int8", StoredType::Int8},      {"char", StoredType::Int8},
        {"i8", StoredType::Int8},        {"int32", StoredType::Int32},
        {"int", StoredType::Int32},      {"i32", StoredType::Int32},
        {"uint32", StoredType::UInt32},  {"uint", StoredType::UInt32},
        {"u32", StoredType::UInt32},     {"int64", StoredType::Int64},
        {"i64", StoredType::Int64},      {"uint64", StoredType::UInt64},
        {"u64", StoredType::UInt64},     {"float64", StoredType::Float64},
        {"double", StoredType::Float64}, {"f64", StoredType::Float64}};
    for (const Alias& alias : kAliases)
        if (name == alias.name) return alias.type;
    try {
        return stored_type_of(parse_voxel_type(name));
    } catch (const Error&) {
        throw Error(
            str_cat("unknown voxel type '", name,
                    "' (known: uint8, int8, uint16, int16, uint32, int32, uint64, "
                    "int64, float32, float64)"));
    }
}

StoredType stored_type_of(VoxelType type) {
    return visit_voxel_type(
        type, [](auto zero) { return StoredTypeOf<decltype(zero)>::value; });
}

VoxelType converted_type(StoredType type) {
    switch (type) {
        case StoredType::UInt8:
            return VoxelType::UInt8;
        case StoredType::UInt16:
            return VoxelType::UInt16;
        case StoredType::Int8:
        case StoredType::Int16:
            return VoxelType::Int16;
        default:
            return VoxelType::Float32;
    }
}

VoxelConverter::VoxelConverter(Volume& volume, StoredType stored)
    : volume_(volume), stored_(stored) {
    if (volume.type() != converted_type(stored))
        throw Error(str_cat("a volume of ", to_string(volume.type()), " cannot hold ",
                            to_string(stored), " values"));
}

void VoxelConverter::convert(std::span<const std::byte> values, std::size_t first) {
    visit_stored_type(stored_, [&](auto stored_zero) {
        using In = decltype(stored_zero);
        visit_voxel_type(volume_.type(), [&](auto voxel_zero) {
            using Out = decltype(voxel_zero);
            const std::size_t count = values.size() / sizeof(In);
            std::vector<In> in(count);  // aligned, whatever the file's offsets
            std::memcpy(in.data(), values.data(), count * sizeof(In));
            Out* out = volume_.data<Out>() + first;
            std::uint64_t changed = 0;
            for (std::size_t i = 0; i < count; ++i) {
                out[i] = Out(in[i]);
                // NaN stays NaN, which compares unequal to itself.
                changed += double(out[i]) != double(in[i]) && in[i] == in[i];
            }
            changed_ += changed;
            converted_ += count;
            range_.add(std::as_bytes(std::span<const Out>(out, count)), volume_.type());
        });
    });
}

void VoxelConverter::finish(const std::string& path) {
    volume_.set_range(range_);
    if (changed_)
        std::fprintf(stderr,
                     "note: %s: %llu of %llu %s values are not exact in %s; "
                     "rounded\n",
                     path.c_str(), static_cast<unsigned long long>(changed_),
                     static_cast<unsigned long long>(converted_),
                     std::string(to_string(stored_)).c_str(),
                     std::string(to_string(volume_.type())).c_str());
}

std::uint64_t stored_volume_bytes(std::string_view subject, std::int64_t dx,
                                  std::int64_t dy, std::int64_t dz, StoredType type) {
    std::uint64_t count = checked_volume_bytes(subject, dx, dy, dz, VoxelType::UInt8);
    if (count > std::numeric_limits<std::uint64_t>::max() / stored_size(type))
        throw Error(subject, str_cat("dimensions ", dx, "x", dy, "x", dz, " overflow"));
    return count * stored_size(type);
}

void read_stored_voxels(std::istream& in, const std::string& path, Volume& volume,
                        StoredType stored, ByteOrder order) {
    if (stored == stored_type_of(volume.type()))
        return read_voxels(in, path, volume, order);
    const std::size_t value_size = stored_size(stored);
    const std::uint64_t bytes = std::uint64_t(volume.voxel_count()) * value_size;
    Progress progress("reading", bytes);
    VoxelConverter converter(volume, stored);
    std::vector<std::byte> chunk(kVoxelChunkBytes);
    for (std::uint64_t at = 0; at < bytes;) {
        auto n = std::size_t(std::min<std::uint64_t>(chunk.size(), bytes - at));
        in.read(reinterpret_cast<char*>(chunk.data()), std::streamsize(n));
        auto got = std::uint64_t(in.gcount());
        if (got != n)
            throw Error(path, str_cat("truncated: expected ", bytes,
                                      " bytes of voxel data, found ", at + got));
        std::span<std::byte> values(chunk.data(), n);
        to_native_order(values, value_size, order);
        converter.convert(values, std::size_t(at / value_size));
        progress.advance(n);
        at += n;
    }
    converter.finish(path);
}

void convert_voxels(std::span<std::byte> values, const std::string& path, Volume& volume,
                    StoredType stored, ByteOrder order) {
    const std::size_t value_size = stored_size(stored);
    VoxelConverter converter(volume, stored);
    for (std::size_t at = 0; at < values.size(); at += kVoxelChunkBytes) {
        std::span<std::byte> chunk =
            values.subspan(at, std::min(kVoxelChunkBytes, values.size() - at));
        to_native_order(chunk, value_size, order);
        converter.convert(chunk, at / value_size);
    }
    converter.finish(path);
}

void read_text_voxels(std::istream& in, const std::string& path, Volume& volume,
                      StoredType stored, Rescale rescale) {
    VoxelConverter converter(volume, stored);
    visit_stored_type(stored, [&](auto zero) {
        using T = decltype(zero);
        std::vector<T> chunk(kVoxelChunkBytes / sizeof(T));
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
                if constexpr (std::is_integral_v<T>) {
                    *value = std::nearbyint(*value);
                    // Converting a value the integer type cannot hold would be undefined.
                    if (!(*value >= double(std::numeric_limits<T>::lowest()) &&
                          *value < double(std::numeric_limits<T>::max()) + 1.0))
                        throw Error(path, str_cat("value ", quoted_excerpt(word),
                                                  " lies outside the range of ",
                                                  to_string(stored)));
                }
                chunk[i] = T(*value);
            }
            converter.convert(std::as_bytes(std::span<const T>(chunk.data(), n)), first);
            first += n;
        }
    });
    converter.finish(path);
}

}  // namespace volvis::io
