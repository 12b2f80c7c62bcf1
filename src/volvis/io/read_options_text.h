// The read options as text, the way the command line (--raw-dims 256x256x113 ...) and the
// Python module's read() take them, and their parsing into ReadOptions. Errors name the
// command-line option, e.g. "--raw-dims: '256x256' is malformed (expected XxYxZ, ...)".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "volvis/io/volume_io.h"

namespace volvis::io {

struct ReadOptionsText {
    // The layout of headerless data: only with raw_dims, which makes the input raw (or,
    // with slice_stack, a numbered slice stack).
    std::optional<std::string> raw_dims;    // "XxYxZ"; a slice stack also "XxY"
    std::optional<std::string> raw_type;    // as parse_stored_type() takes it
    std::optional<std::string> byte_order;  // little or big
    std::optional<std::uint64_t> header_bytes;
    std::optional<std::string> spacing;  // "X,Y,Z"
    bool slice_stack = false;
    std::string max_memory = "8G";  // "8G", "512M", "64K" or bytes
    std::string series;             // DICOM Series Instance UID
    int frame_group = 0;            // DICOM: a volume of a multi-frame file, from 1
    int channel = 0, time = 0;      // TIFF: a channel and time point of a hyperstack
};

// Throws Error naming the option that is wrong, or a layout option given without
// raw_dims ("--raw-type: needs --raw-dims (it describes headerless data)").
ReadOptions parse_read_options(const ReadOptionsText& text);

// "8G", "512M", "64K" or a plain number of bytes; the suffixes are powers of 1024.
std::uint64_t parse_byte_size(std::string_view option, std::string_view text);

}  // namespace volvis::io
