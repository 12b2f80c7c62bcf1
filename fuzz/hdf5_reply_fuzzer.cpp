// libFuzzer target for the replies of the HDF5 reader's child processes
// (io/hdf5_reply.h), in-process: the input is what the parent finds in the reply memory
// it shares with a child (the first kHdf5ReplyBytes of it, zero past the input's end),
// decoded as a dataset, as a child that ended well sends, and as an error message, as
// one that threw sends. Each must give a value or a one-line Error naming the file. A
// dataset decoded must encode back to the input's bytes, and a message decoded must come
// back from its own reply, so a decoder that takes bytes it should not, or loses some,
// is a finding too.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "one_line_error.h"
#include "volvis/io/hdf5_reply.h"

namespace {

using volvis::fuzz::runs_or_refuses;
using namespace volvis::io;

const std::string kPath = "input.h5";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::byte> reply(kHdf5ReplyBytes);
    std::memcpy(reply.data(), data, std::min(size, reply.size()));

    Hdf5Dataset dataset;
    if (runs_or_refuses(kPath, [&] { dataset = decode_hdf5_dataset(kPath, reply); })) {
        std::vector<std::byte> again(kHdf5ReplyBytes);
        encode_hdf5_dataset(dataset, again);
        // The reply starts with its payload's size (uint32); the decoder must have
        // taken every byte of the payload, and the encoder must give them back.
        std::uint32_t payload = 0;
        std::memcpy(&payload, again.data(), sizeof payload);
        if (!std::equal(again.begin(), again.begin() + sizeof payload + payload,
                        reply.begin()))
            std::abort();
    }

    std::string message;
    if (runs_or_refuses(kPath, [&] { message = decode_hdf5_error(kPath, reply); })) {
        std::vector<std::byte> again(kHdf5ReplyBytes);
        encode_hdf5_error(message, again);
        if (decode_hdf5_error(kPath, again) != message) std::abort();
    }
    return 0;
}
