// `volvis render` interrupted by Ctrl-C while it writes its PNG: nothing may be left, no
// partial image and no temporary file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>

#include "test_support.h"

namespace volvis {
namespace {

using testing::ScratchDir;

// Starts `volvis render` writing a large slicer image (quick to render, slow to encode)
// to `output`, with stdout and stderr discarded.
pid_t start_render(const std::string& output) {
    pid_t child = ::fork();
    if (child != 0) return child;
    int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    ::execl(VOLVIS_BINARY, VOLVIS_BINARY, "render", "builtin:marschner-lobb", "--mode",
            "slicer", "--size", "4096", "-o", output.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
}

bool folder_is_empty(const std::filesystem::path& folder) {
    return std::filesystem::directory_iterator(folder) ==
           std::filesystem::directory_iterator();
}

TEST(InterruptedRender, SigintWhileSavingLeavesNoFile) {
    ScratchDir dir;
    pid_t child = start_render(dir.file("out.png"));
    ASSERT_GT(child, 0);
    // Wait until the temporary PNG appears, i.e. the image is being written.
    int status = 0;
    bool exited = false;
    auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
    while (folder_is_empty(dir.path()) && std::chrono::steady_clock::now() < deadline) {
        if (::waitpid(child, &status, WNOHANG) == child) {
            exited = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    ASSERT_FALSE(exited) << "render ended (status " << status << ") before it saved";
    ASSERT_FALSE(folder_is_empty(dir.path())) << "no temporary PNG within 5 minutes";
    ::kill(child, SIGINT);
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "render finished before the signal arrived";
    EXPECT_EQ(WTERMSIG(status), SIGINT);
    EXPECT_TRUE(folder_is_empty(dir.path()));
}

}  // namespace
}  // namespace volvis
