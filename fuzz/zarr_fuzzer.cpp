// libFuzzer target for Zarr stores, a folder format: the input is split at its first two
// NUL bytes (JSON holds none) into the .zarray, the .zattrs (none if empty) and the bytes
// of the one chunk, written as the first chunk of a 3-axis array with either separator
// ("0.0.0", "0/0/0") and of a 2-axis one ("0.0"). The folder is read through io::read_volume,
// exactly as `volvis` reads a folder given on its command line; the chunk-range key and
// every decoder (raw, zlib, gzip, blosc) are reached through the .zarray's fields.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "fuzz_input_file.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::uint8_t* end = data + size;
    const std::uint8_t* zarray_end = std::find(data, end, 0);
    const std::uint8_t* zattrs_begin = zarray_end == end ? end : zarray_end + 1;
    const std::uint8_t* zattrs_end = std::find(zattrs_begin, end, 0);
    const std::uint8_t* chunk_begin = zattrs_end == end ? end : zattrs_end + 1;

    namespace fs = std::filesystem;
    fs::path folder = volvis::fuzz::scratch_folder() + "/array.zarr";
    fs::remove_all(folder);
    fs::create_directories(folder / "0" / "0");
    using volvis::fuzz::write_input;
    write_input("array.zarr/.zarray", data, std::size_t(zarray_end - data));
    if (zattrs_end != zattrs_begin)
        write_input("array.zarr/.zattrs", zattrs_begin,
                    std::size_t(zattrs_end - zattrs_begin));
    for (const char* key : {"0.0.0", "0/0/0", "0.0"})
        write_input(std::string("array.zarr/") + key, chunk_begin,
                    std::size_t(end - chunk_begin));
    volvis::io::ReadOptions options;
    options.max_memory = volvis::fuzz::kMaxMemory;
    try {
        volvis::io::read_volume(folder.string(), options);
    } catch (const volvis::Error&) {
    }
    return 0;
}
