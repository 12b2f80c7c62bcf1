#include "volvis/util/same_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.h"
#include "volvis/util/error.h"

namespace volvis {
namespace {

namespace fs = std::filesystem;

using testing::ScratchDir;
using testing::write_file;

TEST(SameFile, ThroughHardAndSymbolicLinks) {
    ScratchDir dir;
    write_file(dir.file("a.raw"), "a");
    write_file(dir.file("b.raw"), "a");  // the same bytes, another file
    std::filesystem::create_hard_link(dir.file("a.raw"), dir.file("hard.raw"));
    std::filesystem::create_symlink("a.raw", dir.file("soft.raw"));
    EXPECT_TRUE(same_file(dir.file("a.raw"), dir.file("a.raw")));
    EXPECT_TRUE(same_file(dir.file("a.raw"), dir.file("hard.raw")));
    EXPECT_TRUE(same_file(dir.file("soft.raw"), dir.file("a.raw")));
    EXPECT_TRUE(same_file(dir.file("a.raw"), dir.path().string() + "/./a.raw"));
    EXPECT_FALSE(same_file(dir.file("a.raw"), dir.file("b.raw")));
    EXPECT_FALSE(same_file(dir.file("a.raw"), dir.file("new.raw")));
}

TEST(SameFile, FilesNotYetWrittenAreTheSameByPath) {
    ScratchDir dir;
    EXPECT_TRUE(same_file(dir.file("new.png"), dir.path().string() + "/x/../new.png"));
    EXPECT_FALSE(same_file(dir.file("new.png"), dir.file("other.png")));
    std::string relative = "volvis-same-file-test-new.png";  // in the working folder
    EXPECT_TRUE(same_file(relative, (fs::current_path() / relative).string()));
    EXPECT_TRUE(same_file("-", "-"));
    EXPECT_FALSE(same_file("-", dir.file("new.png")));
}

TEST(SameFile, DevicesAreNotFilesToLose) {
    EXPECT_FALSE(same_file("/dev/null", "/dev/null"));
}

TEST(SameFile, OutputsThatAreAnInputOrEachOtherAreRefused) {
    ScratchDir dir;
    write_file(dir.file("scene.json"), "{}");
    std::filesystem::create_symlink("scene.json", dir.file("link.json"));
    EXPECT_NO_THROW(
        check_outputs_spare_inputs({dir.file("out.png")}, {dir.file("scene.json")}));
    try {
        check_outputs_spare_inputs({dir.file("out.png"), dir.file("link.json")},
                                   {dir.file("v.fld"), dir.file("scene.json")});
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  dir.file("link.json") + ": would overwrite the input " +
                      dir.file("scene.json") +
                      "; nothing was written (choose another output name)");
    }
    EXPECT_THROW(check_outputs_spare_inputs({dir.file("a.png"), dir.file("a.png")}, {}),
                 Error);
    EXPECT_THROW(check_outputs_spare_inputs({"-", "-"}, {}), Error);
}

}  // namespace
}  // namespace volvis
