#include "test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace volvis::testing {

bool datasets_available() { return std::filesystem::is_directory(VOLVIS_DATASETS); }

std::string dataset_path(const std::string& relative) {
    return (std::filesystem::path(VOLVIS_DATASETS) / relative).string();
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

CommandResult run_volvis(const std::string& arguments) {
    ScratchDir scratch;
    std::string out_path = scratch.file("stdout"), err_path = scratch.file("stderr");
    std::string command = std::string("'") + VOLVIS_BINARY + "' " + arguments + " >'" +
                          out_path + "' 2>'" + err_path + "' </dev/null";
    int status = std::system(command.c_str());
    CommandResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.out = read_file(out_path);
    result.err = read_file(err_path);
    return result;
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
