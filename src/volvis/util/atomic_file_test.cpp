#include "volvis/util/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>

#include "test_support.h"
#include "volvis/util/error.h"

namespace volvis {
namespace {

using testing::read_file;
using testing::ScratchDir;
using testing::write_file;

int entries_in(const std::filesystem::path& folder) {
    int count = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(folder))
        ++count;
    return count;
}

TEST(AtomicFile, CommitReplacesTheTargetAndLeavesNoTemporary) {
    ScratchDir dir;
    write_file(dir.file("out.txt"), "old");
    {
        AtomicFile file(dir.file("out.txt"));
        file.stream() << "new";
        EXPECT_EQ(read_file(dir.file("out.txt")), "old");  // untouched until commit
        file.commit();
    }
    EXPECT_EQ(read_file(dir.file("out.txt")), "new");
    EXPECT_EQ(entries_in(dir.path()), 1);
}

TEST(AtomicFile, WithoutCommitKeepsTheOldFileAndRemovesTheTemporary) {
    ScratchDir dir;
    write_file(dir.file("out.txt"), "old");
    {
        AtomicFile file(dir.file("out.txt"));
        file.stream() << "half of it";
    }
    EXPECT_EQ(read_file(dir.file("out.txt")), "old");
    EXPECT_EQ(entries_in(dir.path()), 1);
}

TEST(AtomicFile, UnwritableFolderIsAnError) {
    EXPECT_THROW(AtomicFile("/nonexistent-folder/out.txt"), Error);
}

// A child process opens two AtomicFiles, writes part of each and is then signalled, as
// if interrupted in the middle of saving: the handler must remove both temporaries and
// end the child by the signal itself.
void expect_signal_leaves_nothing(int signal_number) {
    ScratchDir dir;
    pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        remove_temporaries_on_signal();
        AtomicFile a(dir.file("a.png")), b(dir.file("b.nrrd"));
        a.stream() << "partial";
        b.stream() << "partial";
        a.stream().flush();
        b.stream().flush();
        std::raise(signal_number);
        ::_exit(0);  // not reached: the handler ends the process by the signal
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << status;
    EXPECT_EQ(WTERMSIG(status), signal_number);
    EXPECT_EQ(entries_in(dir.path()), 0);
}

TEST(AtomicFile, SigintRemovesTheTemporaries) { expect_signal_leaves_nothing(SIGINT); }
TEST(AtomicFile, SigtermRemovesTheTemporaries) { expect_signal_leaves_nothing(SIGTERM); }

}  // namespace
}  // namespace volvis
