// The command-line options that say how to read a volume, shared by every command that
// reads one (info, convert, ...): the layout of headerless data and the memory budget.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "volvis/io/volume_io.h"

namespace volvis::cli {

class VolumeOptions {
  public:
    // Adds --raw-dims, --raw-type, --byte-order, --header-bytes, --spacing, --slice-stack,
    // --max-memory, --series, --frame-group, --channel and --time to `command`.
    void add_to(CLI::App& command);
    // The options given, as read options; throws Error naming the option that is wrong.
    io::ReadOptions read_options() const;

  private:
    std::string raw_dims_, raw_type_, byte_order_ = "little", spacing_;
    std::string max_memory_ = "8G";
    std::string series_;  // DICOM Series Instance UID
    int frame_group_ = 0, channel_ = 0, time_ = 0;
    std::uint64_t header_bytes_ = 0;
    bool slice_stack_ = false;
    CLI::Option* raw_dims_option_ = nullptr;
    std::vector<CLI::Option*> layout_options_;  // meaningful only with --raw-dims
};

}  // namespace volvis::cli
