#include "volvis/util/atomic_file.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <set>
#include <thread>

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

TEST(AtomicFile, AFolderIsAnError) {
    ScratchDir dir;
    std::filesystem::create_directory(dir.file("folder"));
    EXPECT_THROW(AtomicFile(dir.file("folder")), Error);
    EXPECT_TRUE(std::filesystem::is_directory(dir.file("folder")));
}

TEST(AtomicFile, AReplacedFileKeepsItsPermissions) {
    ScratchDir dir;
    std::string path = dir.file("private.txt");
    write_file(path, "old");
    std::filesystem::permissions(
        path, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
    AtomicFile file(path);
    file.stream() << "new";
    file.commit();
    EXPECT_EQ(read_file(path), "new");
    EXPECT_EQ(std::filesystem::status(path).permissions(),
              std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
}

// A link is kept as a link: its final target (through a chain of links, relative ones
// taken from the link's folder) gets the new bytes, by a temporary beside that target.
TEST(AtomicFile, ASymbolicLinkIsKeptAndItsTargetReplaced) {
    ScratchDir dir;
    std::filesystem::create_directory(dir.file("data"));
    write_file(dir.file("data/target.txt"), "old");
    std::filesystem::create_symlink("target.txt", dir.file("data/link.txt"));
    std::filesystem::create_symlink("data/link.txt", dir.file("out.txt"));
    {
        AtomicFile file(dir.file("out.txt"));
        EXPECT_EQ(file.target_path(), dir.file("data/target.txt"));
        EXPECT_EQ(std::filesystem::path(file.temporary_path()).parent_path(),
                  dir.path() / "data");
        file.stream() << "new";
        file.commit();
    }
    EXPECT_TRUE(std::filesystem::is_symlink(dir.file("out.txt")));
    EXPECT_TRUE(std::filesystem::is_symlink(dir.file("data/link.txt")));
    EXPECT_EQ(read_file(dir.file("data/target.txt")), "new");
    EXPECT_EQ(entries_in(dir.path()), 2);           // out.txt, data
    EXPECT_EQ(entries_in(dir.path() / "data"), 2);  // link.txt, target.txt
}

TEST(AtomicFile, ADanglingLinkCreatesItsTarget) {
    ScratchDir dir;
    std::filesystem::create_symlink("new.txt", dir.file("link.txt"));
    AtomicFile file(dir.file("link.txt"));
    file.stream() << "bytes";
    file.commit();
    EXPECT_TRUE(std::filesystem::is_symlink(dir.file("link.txt")));
    EXPECT_EQ(read_file(dir.file("new.txt")), "bytes");
}

TEST(AtomicFile, ALoopOfLinksIsAnError) {
    ScratchDir dir;
    std::filesystem::create_symlink("b", dir.file("a"));
    std::filesystem::create_symlink("a", dir.file("b"));
    EXPECT_THROW(AtomicFile(dir.file("a")), Error);
    EXPECT_TRUE(std::filesystem::is_symlink(dir.file("a")));
}

// A FIFO is written into, as a shell's `>` would, not replaced by a regular file.
TEST(AtomicFile, AFifoIsWrittenThroughAndStaysAFifo) {
    ScratchDir dir;
    std::string fifo = dir.file("pipe");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    // The read end is open before the writer comes, so that opening the write end does
    // not wait; were the FIFO replaced instead, the reader would find no writer and end.
    int read_end = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    ASSERT_GE(read_end, 0);
    ::fcntl(read_end, F_SETFL, ::fcntl(read_end, F_GETFL) & ~O_NONBLOCK);
    std::string received;
    {
        AtomicFile file(fifo);
        EXPECT_TRUE(file.direct());
        std::thread reader([&] {
            char chunk[4096];
            for (ssize_t n; (n = ::read(read_end, chunk, sizeof chunk)) > 0;)
                received.append(chunk, std::size_t(n));
        });
        file.stream() << std::string(200000, 'x') << "end";  // more than a pipe holds
        EXPECT_NO_THROW(file.commit());
        reader.join();
    }
    ::close(read_end);
    EXPECT_EQ(received, std::string(200000, 'x') + "end");
    EXPECT_TRUE(std::filesystem::is_fifo(fifo));
    EXPECT_EQ(entries_in(dir.path()), 1);
}

// The names in /dev, to check that writing a device leaves no file there.
std::set<std::string> dev_entries() {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator("/dev"))
        names.insert(entry.path().filename().string());
    return names;
}

// /dev/full fails every write with ENOSPC: the error is the one of a full disk, and the
// device is neither replaced nor joined by a temporary (as root, a rename would succeed).
TEST(AtomicFile, DevFullGivesTheDiskFullErrorAndStaysADevice) {
    struct stat before {};
    if (::stat("/dev/full", &before) != 0 || !S_ISCHR(before.st_mode))
        GTEST_SKIP() << "no /dev/full";
    std::set<std::string> entries = dev_entries();
    try {
        AtomicFile file("/dev/full");
        EXPECT_TRUE(file.direct());
        file.stream() << std::string(1 << 20, 'x');
        file.commit();
        ADD_FAILURE() << "writing /dev/full succeeded";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "/dev/full: write failed: No space left on device");
    }
    struct stat after {};
    ASSERT_EQ(::stat("/dev/full", &after), 0);
    EXPECT_TRUE(S_ISCHR(after.st_mode));
    EXPECT_EQ(after.st_rdev, before.st_rdev);
    EXPECT_EQ(after.st_ino, before.st_ino);
    EXPECT_EQ(dev_entries(), entries);
}

TEST(AtomicFile, ANameInDevThatIsNoDeviceIsRefused) {
    std::set<std::string> entries = dev_entries();
    EXPECT_THROW(AtomicFile("/dev/volvis-no-such-device.nrrd"), Error);
    EXPECT_EQ(dev_entries(), entries);
}

TEST(AtomicFile, DevNullTakesEverythingAndStaysADevice) {
    AtomicFile file("/dev/null");
    file.stream() << "gone";
    file.commit();
    EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
}

// "-" is standard output: a child process writes through it into a file that its
// standard output was redirected to.
TEST(AtomicFile, DashIsStandardOutput) {
    ScratchDir dir;
    std::string out = dir.file("stdout");
    pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        ::dup2(fd, STDOUT_FILENO);
        try {
            AtomicFile file("-");
            file.stream() << "to standard output";
            file.commit();
        } catch (...) {
            ::_exit(1);
        }
        ::_exit(0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
    EXPECT_EQ(read_file(out), "to standard output");
    EXPECT_EQ(entries_in(dir.path()), 1);
    EXPECT_FALSE(std::filesystem::exists("-"));  // no file of that name was made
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
