#include "volvis/io/hdf5_reply.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <initializer_list>

#include "volvis/io/header_fields.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

constexpr std::size_t kSizeBytes = sizeof(std::uint32_t);
// The stored type, the dims and the spacing before a dataset's name.
constexpr std::size_t kDatasetFieldBytes =
    1 + 3 * sizeof(std::int64_t) + 3 * sizeof(float);
constexpr std::size_t kMaxNameBytes = 4095;
static_assert(kSizeBytes + kDatasetFieldBytes + kMaxNameBytes <= kHdf5ReplyBytes);

// Writes the payload made of `parts` into `reply`, its size in front.
void write_reply(std::span<std::byte> reply,
                 std::initializer_list<std::span<const std::byte>> parts) {
    std::uint32_t size = 0;
    for (std::span<const std::byte> part : parts) {
        std::memcpy(reply.data() + kSizeBytes + size, part.data(), part.size());
        size += std::uint32_t(part.size());
    }
    std::memcpy(reply.data(), &size, kSizeBytes);
}

// The payload of a reply, or throws Error naming `path` if its size does not fit.
std::span<const std::byte> payload(const std::string& path,
                                   std::span<const std::byte> reply) {
    std::uint32_t size = 0;
    if (reply.size() >= kSizeBytes) std::memcpy(&size, reply.data(), kSizeBytes);
    if (reply.size() < kSizeBytes || size > reply.size() - kSizeBytes)
        throw Error(path, str_cat("the process reading the file sent a damaged reply (",
                                  size, " bytes promised in ", reply.size(), ")"));
    return reply.subspan(kSizeBytes, size);
}

}  // namespace

void check_hdf5_dataset(const std::string& path, const Hdf5Dataset& dataset) {
    const std::string& name = dataset.name;
    if (name.size() > kMaxNameBytes)
        throw Error(path, str_cat("dataset name of ", name.size(), " bytes is too long"));
    if (name.empty() || name[0] != '/' || name.find('\0') != std::string::npos)
        throw Error(path,
                    str_cat("dataset name ", quoted_excerpt(name), " is not a path"));
    if (int(dataset.stored) < int(StoredType::Int8) ||
        int(dataset.stored) > int(StoredType::Float64))
        throw Error(path, str_cat("element type ", int(dataset.stored), " is unknown"));
    const std::int64_t* d = dataset.dims;
    if (std::min({d[0], d[1], d[2]}) < 1)
        throw Error(path, str_cat("dimensions ", d[0], "x", d[1], "x", d[2],
                                  " must all be positive"));
    if (std::max({d[0], d[1], d[2]}) > INT32_MAX)
        throw Error(path,
                    str_cat("dimension ", std::max({d[0], d[1], d[2]}), " is too large"));
    for (float step : dataset.spacing)
        if (!std::isfinite(step) || step <= 0.f)
            throw Error(path, str_cat("spacing ", step, " is not a positive number"));
}

void encode_hdf5_dataset(const Hdf5Dataset& dataset, std::span<std::byte> reply) {
    const auto stored = std::uint8_t(dataset.stored);
    write_reply(reply, {std::as_bytes(std::span(&stored, 1)),
                        std::as_bytes(std::span(dataset.dims)),
                        std::as_bytes(std::span(dataset.spacing)),
                        std::as_bytes(std::span(dataset.name))});
}

void encode_hdf5_error(std::string_view message, std::span<std::byte> reply) {
    message = message.substr(0, reply.size() - kSizeBytes);
    write_reply(reply, {std::as_bytes(std::span(message))});
}

Hdf5Dataset decode_hdf5_dataset(const std::string& path,
                                std::span<const std::byte> reply) {
    std::span<const std::byte> bytes = payload(path, reply);
    if (bytes.size() < kDatasetFieldBytes)
        throw Error(path, str_cat("the process reading the file sent a damaged reply (",
                                  bytes.size(), " bytes for a dataset)"));
    Hdf5Dataset dataset;
    std::uint8_t stored = 0;
    std::memcpy(&stored, bytes.data(), 1);
    dataset.stored = StoredType(stored);
    std::memcpy(dataset.dims, bytes.data() + 1, sizeof dataset.dims);
    std::memcpy(dataset.spacing, bytes.data() + 1 + sizeof dataset.dims,
                sizeof dataset.spacing);
    dataset.name.assign(reinterpret_cast<const char*>(bytes.data()) + kDatasetFieldBytes,
                        bytes.size() - kDatasetFieldBytes);
    check_hdf5_dataset(path, dataset);
    return dataset;
}

std::string decode_hdf5_error(const std::string& path, std::span<const std::byte> reply) {
    std::span<const std::byte> bytes = payload(path, reply);
    std::string message(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    // The child's Errors name the file; the text after the name is the problem, in one
    // line of printable characters (the path is the caller's and may hold anything).
    const std::string prefix = path + ": ";
    std::string_view problem =
        std::string_view(message).substr(std::min(prefix.size(), message.size()));
    if (message.rfind(prefix, 0) != 0 || problem.empty() ||
        std::any_of(problem.begin(), problem.end(),
                    [](char c) { return std::iscntrl(static_cast<unsigned char>(c)); }))
        throw Error(path, str_cat("the process reading the file sent a damaged message (",
                                  quoted_excerpt(message), ")"));
    return message;
}

}  // namespace volvis::io
