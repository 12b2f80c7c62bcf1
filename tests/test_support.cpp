#include "test_support.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "volvis/io/volume_io.h"

namespace volvis::testing {

bool datasets_available() { return std::filesystem::is_directory(VOLVIS_DATASETS); }

std::string dataset_path(const std::string& relative) {
    return (std::filesystem::path(VOLVIS_DATASETS) / relative).string();
}

Volume read_ct_head() {
    io::ReadOptions options;
    options.slice_stack = true;
    options.raw =
        io::RawLayout{{256, 256, 0}, VoxelType::Int16, io::ByteOrder::Big, 0, {1, 1, 2}};
    return io::read_volume(dataset_path("CThead"), options);
}

ScratchDir::ScratchDir() {
    static std::atomic<int> counter{0};
    path_ =
        std::filesystem::temp_directory_path() /
        ("volvis-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

void write_file(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace volvis::testing
