#include "volvis/io/zarr_codec.h"

#include <blosc.h>

#include <climits>
#include <fstream>
#include <sstream>

#include "volvis/io/gzip.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

// An integer member of a compressor's object, or `fallback` where it is absent.
int int_member(const nlohmann::json& object, const char* key, int fallback,
               const std::string& zarray_path) {
    auto it = object.find(key);
    if (it == object.end()) return fallback;
    if (!it->is_number_integer())
        throw Error(zarray_path, str_cat("compressor's \"", key, "\" is not an integer"));
    return it->get<int>();
}

std::vector<char> read_whole_file(const std::string& path, std::uint64_t size) {
    std::vector<char> bytes(size);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open");
    in.read(bytes.data(), std::streamsize(size));
    if (std::uint64_t(in.gcount()) != size)
        throw Error(path,
                    str_cat("truncated: read ", in.gcount(), " of ", size, " bytes"));
    return bytes;
}

void decode_blosc(const std::string& path, std::uint64_t size, std::span<std::byte> out) {
    // Blosc stores incompressible data as a copy behind its header, so no valid chunk is
    // larger than that; the check keeps a huge file from being read into memory.
    if (out.size() > std::size_t(INT_MAX) - BLOSC_MAX_OVERHEAD)
        throw Error(path, "chunk is larger than blosc can hold (2 GiB)");
    if (size > out.size() + BLOSC_MAX_OVERHEAD)
        throw Error(path,
                    str_cat("blosc chunk of ", size, " bytes is larger than a chunk of ",
                            out.size(), " bytes can compress to"));
    std::vector<char> compressed = read_whole_file(path, size);
    std::size_t holds = 0;
    if (blosc_cbuffer_validate(compressed.data(), compressed.size(), &holds) != 0)
        throw Error(path, "corrupt blosc data (bad header or truncated)");
    if (holds != out.size())
        throw Error(path, str_cat("blosc chunk holds ", holds, " bytes, a chunk is ",
                                  out.size()));
    int decoded = blosc_decompress_ctx(compressed.data(), out.data(), out.size(), 1);
    if (decoded < 0 || std::size_t(decoded) != out.size())
        throw Error(path, "corrupt blosc data");
}

}  // namespace

ZarrCodec parse_zarr_compressor(const nlohmann::json& compressor,
                                const std::string& zarray_path) {
    ZarrCodec codec;
    if (compressor.is_null()) return codec;
    if (!compressor.is_object() || !compressor.contains("id") ||
        !compressor["id"].is_string())
        throw Error(zarray_path,
                    "\"compressor\" is neither null nor an object with an \"id\"");
    std::string id = compressor["id"].get<std::string>();
    if (id == "zlib" || id == "gzip") {
        codec.kind = id == "zlib" ? ZarrCodec::Kind::Zlib : ZarrCodec::Kind::Gzip;
        codec.level = int_member(compressor, "level", 1, zarray_path);
        return codec;
    }
    if (id == "blosc") {
        codec.kind = ZarrCodec::Kind::Blosc;
        codec.level = int_member(compressor, "clevel", 5, zarray_path);
        codec.blosc_shuffle = int_member(compressor, "shuffle", 1, zarray_path);
        if (auto cname = compressor.find("cname");
            cname != compressor.end() && cname->is_string())
            codec.blosc_cname = cname->get<std::string>();
        return codec;
    }
    throw Error(zarray_path, str_cat("compressor '", id,
                                     "' is not read (read: none, zlib, gzip, blosc)"));
}

nlohmann::json to_json(const ZarrCodec& codec) {
    switch (codec.kind) {
        case ZarrCodec::Kind::None:
            break;
        case ZarrCodec::Kind::Zlib:
            return {{"id", "zlib"}, {"level", codec.level}};
        case ZarrCodec::Kind::Gzip:
            return {{"id", "gzip"}, {"level", codec.level}};
        case ZarrCodec::Kind::Blosc:
            // numcodecs' Blosc always writes all four; blocksize 0 lets blosc choose.
            return {{"id", "blosc"},
                    {"cname", codec.blosc_cname},
                    {"clevel", codec.level},
                    {"shuffle", codec.blosc_shuffle},
                    {"blocksize", 0}};
    }
    return nullptr;
}

void decode_zarr_chunk(const std::string& chunk_path, const ZarrCodec& codec,
                       std::span<std::byte> out) {
    std::uint64_t size = file_size(chunk_path);
    switch (codec.kind) {
        case ZarrCodec::Kind::None: {
            if (size != out.size())
                throw Error(chunk_path,
                            str_cat(size < out.size() ? "truncated: " : "", "holds ",
                                    size, " bytes, a chunk is ", out.size()));
            std::ifstream in(chunk_path, std::ios::binary);
            if (!in) throw Error(chunk_path, "cannot open");
            in.read(reinterpret_cast<char*>(out.data()), std::streamsize(out.size()));
            if (std::uint64_t(in.gcount()) != out.size())
                throw Error(chunk_path, "truncated");
            return;
        }
        case ZarrCodec::Kind::Zlib:
        case ZarrCodec::Kind::Gzip: {
            std::ifstream in(chunk_path, std::ios::binary);
            if (!in) throw Error(chunk_path, "cannot open");
            inflate_exact(in, chunk_path, out, size);
            return;
        }
        case ZarrCodec::Kind::Blosc:
            decode_blosc(chunk_path, size, out);
            return;
    }
}

std::vector<std::byte> encode_zarr_chunk(std::span<const std::byte> chunk,
                                         const ZarrCodec& codec, std::size_t type_size) {
    auto as_bytes = [](const std::string& s) {
        auto begin = reinterpret_cast<const std::byte*>(s.data());
        return std::vector<std::byte>(begin, begin + s.size());
    };
    switch (codec.kind) {
        case ZarrCodec::Kind::None:
            break;
        case ZarrCodec::Kind::Zlib:
        case ZarrCodec::Kind::Gzip: {
            std::ostringstream sink;
            write_deflated(
                sink,
                codec.kind == ZarrCodec::Kind::Zlib ? Container::Zlib : Container::Gzip,
                [&](std::ostream& out) {
                    out.write(reinterpret_cast<const char*>(chunk.data()),
                              std::streamsize(chunk.size()));
                });
            if (!sink) throw Error("deflate", "compression failed");
            return as_bytes(sink.str());
        }
        case ZarrCodec::Kind::Blosc: {
            if (chunk.size() > std::size_t(INT_MAX) - BLOSC_MAX_OVERHEAD)
                throw Error("blosc", "chunk is larger than blosc can hold (2 GiB)");
            std::vector<std::byte> out(chunk.size() + BLOSC_MAX_OVERHEAD);
            int bytes = blosc_compress_ctx(codec.level, codec.blosc_shuffle, type_size,
                                           chunk.size(), chunk.data(), out.data(),
                                           out.size(), codec.blosc_cname.c_str(), 0, 1);
            if (bytes <= 0)
                throw Error("blosc",
                            str_cat("compression with '", codec.blosc_cname, "' failed"));
            out.resize(std::size_t(bytes));
            return out;
        }
    }
    return {chunk.begin(), chunk.end()};
}

}  // namespace volvis::io
