// libFuzzer target for one volume format: the input becomes a file whose name ends in
// VOLVIS_FUZZ_EXTENSION (set per target by CMakeLists.txt) and is read through
// io::read_volume, exactly as `volvis` reads a file given on its command line. A reader
// may accept the input or throw volvis::Error; any other exception, crash, leak or
// sanitizer report is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_input_file.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string path =
        volvis::fuzz::write_input("input" VOLVIS_FUZZ_EXTENSION, data, size);
    volvis::io::ReadOptions options;
    options.max_memory = volvis::fuzz::kMaxMemory;
    try {
        volvis::io::read_volume(path, options);
    } catch (const volvis::Error&) {
    }
    return 0;
}
