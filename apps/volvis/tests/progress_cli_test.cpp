// The progress bar of `volvis`: drawn on stderr only when it is a terminal (here a
// pseudo-terminal that script(1) opens) and the job runs longer than half a second, and
// never seen by pipes and files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "test_support.h"

namespace volvis {
namespace {

using testing::ScratchDir;

bool have_script() { return std::system("command -v script >/dev/null 2>&1") == 0; }

// What `shell_command` writes to the terminal script(1) gives it, with the terminal's
// carriage returns before newlines taken out again.
std::string terminal_output(const std::string& shell_command) {
    ScratchDir dir;
    std::string typescript = dir.file("out");
    std::string command = "script -qec \"" + shell_command + "\" /dev/null >'" +
                          typescript + "' </dev/null";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    std::string out = testing::read_file(typescript), text;
    for (std::size_t i = 0; i < out.size(); ++i)
        if (!(out[i] == '\r' && i + 1 < out.size() && out[i + 1] == '\n')) text += out[i];
    return text;
}

TEST(ProgressCli, NothingIsWrittenWhenStderrIsNotATerminal) {
    ScratchDir dir;
    testing::CommandResult info = testing::run_volvis("info builtin:sphere:32");
    ASSERT_EQ(info.exit_code, 0) << info.err;
    EXPECT_EQ(info.err, "");
    // A slow reader of standard output keeps the writer busy for a second.
    std::string command = std::string("'") + VOLVIS_BINARY +
                          "' convert builtin:sphere:64 - --format nrrd 2>'" +
                          dir.file("err") + "' | (sleep 1; cat >/dev/null)";
    ASSERT_EQ(std::system(command.c_str()), 0);
    EXPECT_EQ(testing::read_file(dir.file("err")), "-: 64 x 64 x 64 float32\n");
}

TEST(ProgressCli, AShortLoadOnATerminalDrawsNothing) {
    if (!have_script()) GTEST_SKIP() << "no script(1) to open a terminal";
    testing::CommandResult piped = testing::run_volvis("info builtin:sphere:32");
    ASSERT_EQ(piped.exit_code, 0) << piped.err;
    EXPECT_EQ(
        terminal_output(std::string("'") + VOLVIS_BINARY + "' info builtin:sphere:32"),
        piped.out);
}

TEST(ProgressCli, ALongJobOnATerminalDrawsTheBarAndErasesIt) {
    if (!have_script()) GTEST_SKIP() << "no script(1) to open a terminal";
    // Standard output is a pipe read only after a second, stderr the terminal.
    std::string out = terminal_output(std::string("'") + VOLVIS_BINARY +
                                      "' convert builtin:sphere:64 - --format nrrd | "
                                      "(sleep 1; cat >/dev/null)");
    std::size_t bar = out.find("\rwriting  100%");
    ASSERT_NE(bar, std::string::npos) << out;
    EXPECT_NE(out.find(" MB/s  0:00 left", bar), std::string::npos) << out;
    // Erased with spaces before the summary line is printed.
    std::size_t erase = out.find("\r ", bar + 1);
    ASSERT_NE(erase, std::string::npos) << out;
    EXPECT_EQ(out.substr(out.find('\r', erase + 1)), "\r-: 64 x 64 x 64 float32\n");
}

}  // namespace
}  // namespace volvis
