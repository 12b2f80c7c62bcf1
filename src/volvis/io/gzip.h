// Bounded inflating and streaming deflating of gzip and zlib data, for the formats that
// store compressed voxels (NRRD "gzip", MetaImage "CompressedData").
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <limits>
#include <span>
#include <string>

namespace volvis::io {

enum class Container { Gzip, Zlib };

// The most bytes that `compressed_bytes` of deflate data can possibly expand to (deflate
// cannot compress better than about 1032:1), so that a file whose header promises far
// more voxels than its compressed data could hold fails before anything is allocated.
std::uint64_t max_inflated_size(std::uint64_t compressed_bytes);

// Inflates a gzip or zlib stream (told apart by its header) read from `in`, consuming at
// most `max_input` bytes, into exactly `out.size()` bytes. Reads the input in chunks and
// never writes beyond `out`. Throws Error naming `path` if the stream is corrupt, ends
// before filling `out` (truncated) or would produce more than `out.size()` bytes. Bytes
// after the end of the stream are ignored; concatenated gzip members are joined.
void inflate_exact(std::istream& in, const std::string& path, std::span<std::byte> out,
                   std::uint64_t max_input = std::numeric_limits<std::uint64_t>::max());

// Runs `produce` on a stream whose bytes are compressed into `sink` as one gzip or zlib
// stream, which is complete when this returns. Errors show up as `sink`'s failed state.
void write_deflated(std::ostream& sink, Container container,
                    const std::function<void(std::ostream&)>& produce);

}  // namespace volvis::io
