// The compressors of Zarr v2 chunks that VolVis reads and writes, as numcodecs names them
// in a .zarray's "compressor": none (null), "zlib", "gzip" and "blosc".
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

namespace volvis::io {

struct ZarrCodec {
    enum class Kind { None, Zlib, Gzip, Blosc };
    Kind kind = Kind::None;
    // zlib and gzip: the deflate level; blosc: clevel.
    int level = 5;
    // blosc only: the internal compressor and shuffle (0 none, 1 byte, 2 bit).
    std::string blosc_cname = "lz4";
    int blosc_shuffle = 1;
};

// The codec of a .zarray's "compressor" value (null or an object with an "id"); throws
// Error naming `zarray_path` for compressors VolVis cannot decode.
ZarrCodec parse_zarr_compressor(const nlohmann::json& compressor,
                                const std::string& zarray_path);
// The "compressor" value that names `codec`, as numcodecs writes it.
nlohmann::json to_json(const ZarrCodec& codec);

// Decodes the chunk file `chunk_path` into exactly `out.size()` bytes (the chunk's bytes
// in the array's byte order). Throws Error naming the file if it is truncated, corrupt
// or holds more or fewer bytes than a chunk.
void decode_zarr_chunk(const std::string& chunk_path, const ZarrCodec& codec,
                       std::span<std::byte> out);

// The bytes of a chunk file holding `chunk`, whose voxels are `type_size` bytes each
// (blosc shuffles by it).
std::vector<std::byte> encode_zarr_chunk(std::span<const std::byte> chunk,
                                         const ZarrCodec& codec, std::size_t type_size);

}  // namespace volvis::io
