// libFuzzer target for numbered slice stacks (and so for headerless data): the first five
// bytes of the input choose the layout given on the command line (x, y, voxel type, number
// of slice files, byte order), the rest is split among the slice files s.1 ... s.N, the
// last taking the remainder, so slices come out short, exact and long.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "fuzz_input_file.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

namespace {

constexpr std::size_t kLayoutBytes = 5;
constexpr int kMaxSlices = 8;

volvis::io::RawLayout layout_of(const std::uint8_t* layout) {
    volvis::io::RawLayout raw;
    raw.dims = {1 + layout[0] % 32, 1 + layout[1] % 32, layout[3] % (kMaxSlices + 1)};
    raw.type = volvis::VoxelType(layout[2] % 4);
    raw.byte_order =
        layout[4] % 2 ? volvis::io::ByteOrder::Big : volvis::io::ByteOrder::Little;
    return raw;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < kLayoutBytes) return 0;
    volvis::io::ReadOptions options;
    options.max_memory = volvis::fuzz::kMaxMemory;
    options.slice_stack = true;
    options.raw = layout_of(data);
    data += kLayoutBytes;
    size -= kLayoutBytes;

    std::filesystem::path folder = volvis::fuzz::scratch_folder() + "/stack";
    std::filesystem::remove_all(folder);
    std::filesystem::create_directory(folder);
    int slices = 1 + int(size % kMaxSlices);
    std::size_t slice_bytes = size / slices;
    for (int i = 1; i <= slices; ++i) {
        std::size_t bytes = i < slices ? slice_bytes : size - slice_bytes * (slices - 1);
        volvis::fuzz::write_input("stack/s." + std::to_string(i), data, bytes);
        data += bytes;
    }
    try {
        volvis::io::read_volume((folder / "s").string(), options);
    } catch (const volvis::Error&) {
    }
    return 0;
}
