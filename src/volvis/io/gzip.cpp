#include "volvis/io/gzip.h"

#include <zlib.h>

#include <algorithm>
#include <istream>
#include <ostream>
#include <streambuf>
#include <vector>

#include "volvis/util/error.h"
#include "volvis/util/progress.h"

namespace volvis::io {

namespace {

constexpr std::size_t kChunk = 256 * 1024;
// zlib counts buffer sizes in 32-bit uInt, so larger outputs are handed over in slices;
// slices of a few MiB also let a progress bar move while a volume inflates.
constexpr std::size_t kMaxSlice = std::size_t(4) << 20;

// Owns a z_stream set up for inflating; inflateEnd runs however the caller leaves.
class Inflater {
  public:
    explicit Inflater(const std::string& path) {
        // 15 + 32: the largest window, and accept either a gzip or a zlib header.
        if (inflateInit2(&stream_, 15 + 32) != Z_OK)
            throw Error(path, "cannot start decompressing (out of memory?)");
    }
    ~Inflater() { inflateEnd(&stream_); }
    Inflater(const Inflater&) = delete;
    Inflater& operator=(const Inflater&) = delete;
    z_stream& stream() { return stream_; }

  private:
    z_stream stream_{};
};

// Feeds chunks of `in` to a z_stream, stopping after `limit` bytes.
class ChunkReader {
  public:
    ChunkReader(std::istream& in, std::uint64_t limit)
        : in_(in), left_(limit), buffer_(kChunk) {}

    // Refills stream.next_in if it is empty; false once all input is consumed.
    bool refill(z_stream& stream) {
        if (stream.avail_in > 0) return true;
        if (left_ == 0 || !in_) return false;
        auto want = std::streamsize(std::min<std::uint64_t>(left_, buffer_.size()));
        in_.read(reinterpret_cast<char*>(buffer_.data()), want);
        auto got = std::uint64_t(in_.gcount());
        left_ -= got;
        stream.next_in = buffer_.data();
        stream.avail_in = uInt(got);
        return got > 0;
    }

  private:
    std::istream& in_;
    std::uint64_t left_;
    std::vector<Bytef> buffer_;
};

[[noreturn]] void throw_truncated(const std::string& path, std::size_t produced,
                                  std::size_t expected) {
    if (produced < expected)
        throw Error(path, str_cat("truncated: compressed data ends after ", produced,
                                  " of ", expected, " bytes of voxel data"));
    throw Error(path, "truncated: compressed data ends before its end marker");
}

// A streambuf that deflates what is written into it and passes the result to a sink.
class DeflateBuffer : public std::streambuf {
  public:
    DeflateBuffer(std::ostream& sink, Container container)
        : sink_(sink), input_(kChunk), output_(kChunk) {
        int window_bits = container == Container::Gzip ? 15 + 16 : 15;
        if (deflateInit2(&stream_, Z_DEFAULT_COMPRESSION, Z_DEFLATED, window_bits, 8,
                         Z_DEFAULT_STRATEGY) != Z_OK)
            throw Error("zlib", "cannot start compressing (out of memory?)");
        setp(input_.data(), input_.data() + input_.size());
    }
    ~DeflateBuffer() override { deflateEnd(&stream_); }

    // Compresses what is buffered and ends the stream.
    void finish() {
        if (!compress(Z_FINISH)) sink_.setstate(std::ios::badbit);
    }

  protected:
    int_type overflow(int_type ch) override {
        if (!compress(Z_NO_FLUSH)) return traits_type::eof();
        if (!traits_type::eq_int_type(ch, traits_type::eof())) {
            *pptr() = traits_type::to_char_type(ch);
            pbump(1);
        }
        return traits_type::not_eof(ch);
    }

  private:
    // Deflates the put area; with Z_FINISH until the stream has ended.
    bool compress(int flush) {
        stream_.next_in = reinterpret_cast<Bytef*>(pbase());
        stream_.avail_in = uInt(pptr() - pbase());
        for (;;) {
            stream_.next_out = output_.data();
            stream_.avail_out = uInt(output_.size());
            int rc = deflate(&stream_, flush);
            if (rc == Z_STREAM_ERROR) return false;
            sink_.write(reinterpret_cast<const char*>(output_.data()),
                        std::streamsize(output_.size() - stream_.avail_out));
            if (!sink_) return false;
            // Without Z_FINISH, deflate has taken all input once it leaves output space.
            if (flush == Z_FINISH ? rc == Z_STREAM_END : stream_.avail_out != 0) break;
        }
        setp(input_.data(), input_.data() + input_.size());
        return true;
    }

    std::ostream& sink_;
    z_stream stream_{};
    std::vector<char> input_;
    std::vector<Bytef> output_;
};

}  // namespace

std::uint64_t max_inflated_size(std::uint64_t compressed_bytes) {
    // 1032:1 is deflate's limit; the slack covers headers of tiny streams.
    constexpr std::uint64_t kRatio = 1032, kSlack = 1024;
    if (compressed_bytes > (std::numeric_limits<std::uint64_t>::max() - kSlack) / kRatio)
        return std::numeric_limits<std::uint64_t>::max();
    return compressed_bytes * kRatio + kSlack;
}

void inflate_exact(std::istream& in, const std::string& path, std::span<std::byte> out,
                   std::uint64_t max_input) {
    Inflater inflater(path);
    z_stream& stream = inflater.stream();
    ChunkReader reader(in, max_input);
    std::size_t produced = 0;
    Progress progress("reading", out.size());
    Bytef overflow_probe;  // output space once `out` is full, to catch excess data
    for (;;) {
        reader.refill(stream);
        std::size_t room = out.size() - produced;
        stream.next_out =
            room > 0 ? reinterpret_cast<Bytef*>(out.data() + produced) : &overflow_probe;
        stream.avail_out = room > 0 ? uInt(std::min(room, kMaxSlice)) : 1;
        uInt before = stream.avail_out;
        int rc = inflate(&stream, Z_NO_FLUSH);
        std::size_t written = before - stream.avail_out;
        if (room == 0 && written > 0)
            throw Error(path, str_cat("compressed data expands beyond the ", out.size(),
                                      " bytes of voxel data the header promises"));
        produced += written;
        progress.advance(written);
        if (rc == Z_STREAM_END) {
            if (produced == out.size()) return;
            if (!reader.refill(stream)) throw_truncated(path, produced, out.size());
            inflateReset(&stream);       // another gzip member follows
        } else if (rc == Z_BUF_ERROR) {  // no progress: more input is needed
            if (!reader.refill(stream)) throw_truncated(path, produced, out.size());
        } else if (rc != Z_OK) {
            throw Error(path, str_cat("corrupt compressed data: ",
                                      stream.msg ? stream.msg : zError(rc)));
        }
    }
}

void write_deflated(std::ostream& sink, Container container,
                    const std::function<void(std::ostream&)>& produce) {
    DeflateBuffer buffer(sink, container);
    std::ostream compressed(&buffer);
    produce(compressed);
    if (!compressed) sink.setstate(std::ios::badbit);
    buffer.finish();
}

}  // namespace volvis::io
