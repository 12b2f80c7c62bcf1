#include "volvis/io/mgh.h"

#include <zlib.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <istream>
#include <memory>
#include <streambuf>

#include "volvis/io/voxel_conversion.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

constexpr std::size_t kHeaderBytes = 284;

// A read-only stream buffer over zlib's gz* functions, which read gzip files and plain
// ones alike. A corrupt stream throws Error (the stream must have badbit in its
// exception mask for it to come through).
class GzipFileBuffer : public std::streambuf {
  public:
    explicit GzipFileBuffer(const std::string& path) : path_(path) {
        file_ = gzopen(path.c_str(), "rb");
        if (!file_) throw Error(path, "cannot open");
    }
    ~GzipFileBuffer() override { gzclose(file_); }
    GzipFileBuffer(const GzipFileBuffer&) = delete;
    GzipFileBuffer& operator=(const GzipFileBuffer&) = delete;

  protected:
    int_type underflow() override {
        int n = gzread(file_, buffer_.data(), unsigned(buffer_.size()));
        if (n < 0) {
            int code = 0;
            const char* message = gzerror(file_, &code);
            throw Error(path_, str_cat("corrupt gzip data (", message, ")"));
        }
        if (n == 0) return traits_type::eof();
        setg(buffer_.data(), buffer_.data(), buffer_.data() + n);
        return traits_type::to_int_type(buffer_[0]);
    }

  private:
    std::string path_;
    gzFile file_ = nullptr;
    std::array<char, 1 << 16> buffer_{};
};

std::int32_t int_at(const std::array<std::byte, kHeaderBytes>& h, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, h.data() + at, 4);
    return std::int32_t(__builtin_bswap32(v));
}

float float_at(const std::array<std::byte, kHeaderBytes>& h, std::size_t at) {
    std::int32_t v = int_at(h, at);
    float f;
    std::memcpy(&f, &v, 4);
    return f;
}

StoredType stored_type(const std::string& path, std::int32_t type) {
    switch (type) {
        case 0:
            return StoredType::UInt8;
        case 1:
            return StoredType::Int32;
        case 3:
            return StoredType::Float32;
        case 4:
            return StoredType::Int16;
        default:
            throw Error(path, str_cat("MGH type ", type,
                                      " is not read (types read: 0 uchar, 1 int, 3 "
                                      "float, 4 short)"));
    }
}

Vec3f spacing_of(const std::array<std::byte, kHeaderBytes>& h) {
    std::uint16_t flag;
    std::memcpy(&flag, h.data() + 28, 2);
    if (__builtin_bswap16(flag) == 0) return {1.f, 1.f, 1.f};
    float s[3];
    for (int axis = 0; axis < 3; ++axis) {
        float size = float_at(h, 30 + 4 * std::size_t(axis));
        s[axis] = std::isfinite(size) && size > 0.f ? size : 1.f;
    }
    return {s[0], s[1], s[2]};
}

}  // namespace

Volume read_mgh(const std::string& path, const ReadOptions& options, FileList* files) {
    note_read(files, path);
    file_size(path);  // a clear message for a missing file
    GzipFileBuffer buffer(path);
    std::istream in(&buffer);
    in.exceptions(std::ios::badbit);
    std::array<std::byte, kHeaderBytes> h{};
    in.read(reinterpret_cast<char*>(h.data()), kHeaderBytes);
    if (std::size_t(in.gcount()) != kHeaderBytes)
        throw Error(path, str_cat("truncated: an MGH header is ", kHeaderBytes,
                                  " bytes, the file holds ", in.gcount()));
    if (int_at(h, 0) != 1)
        throw Error(path, str_cat("not an MGH file: version ", int_at(h, 0),
                                  " where 1 is expected"));
    StoredType type = stored_type(path, int_at(h, 20));
    std::int64_t frames = int_at(h, 16);
    if (frames < 1)
        throw Error(path, str_cat("frame count ", frames, " is not positive"));
    Volume volume = allocate_volume(path, int_at(h, 4), int_at(h, 8), int_at(h, 12),
                                    converted_type(type), options);
    if (frames > 1)
        std::fprintf(stderr, "note: %s holds %lld frames; reading the first\n",
                     path.c_str(), static_cast<long long>(frames));
    read_stored_voxels(in, path, volume, type, ByteOrder::Big);
    volume.set_spacing(spacing_of(h));
    return volume;
}

}  // namespace volvis::io
