#include "fuzz_input_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace volvis::fuzz {

namespace {

std::string make_scratch_folder() {
    std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
    std::filesystem::path folder = base / ("volvis-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder);
    // A companion data file for the headers whose voxels live in another file (Voreen
    // .dat, detached NRRD, MetaImage .mhd): the seeds name it "data.raw".
    std::ofstream raw(folder / "data.raw", std::ios::binary);
    for (int i = 0; i < 4096; ++i) raw.put(char(i * 37));
    return folder.string();
}

// The folder, removed at exit when the static holding it is destroyed.
struct ScratchFolder {
    std::string path = make_scratch_folder();
    ~ScratchFolder() {
        std::error_code ignored;
        std::filesystem::remove_all(path, ignored);
    }
};

}  // namespace

const std::string& scratch_folder() {
    static const ScratchFolder folder;
    return folder.path;
}

std::string write_input(const std::string& name, const std::uint8_t* data,
                        std::size_t size) {
    std::string path = scratch_folder() + "/" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return path;
}

}  // namespace volvis::fuzz
