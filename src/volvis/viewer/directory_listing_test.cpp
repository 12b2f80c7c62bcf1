#include "volvis/viewer/directory_listing.h"

#include <gtest/gtest.h>

#include "test_support.h"
#include "volvis/util/error.h"

namespace volvis::viewer {
namespace {

TEST(DirectoryListing, ListsParentThenFoldersThenFilesSortedWithoutHiddenOnes) {
    volvis::testing::ScratchDir dir;
    std::filesystem::create_directory(dir.path() / "zeta");
    std::filesystem::create_directory(dir.path() / "alpha");
    volvis::testing::write_file(dir.file("b.nrrd"), "x");
    volvis::testing::write_file(dir.file("a.raw"), "x");
    volvis::testing::write_file(dir.file(".hidden"), "x");
    std::vector<DirectoryEntry> expected{{"..", true},
                                         {"alpha", true},
                                         {"zeta", true},
                                         {"a.raw", false},
                                         {"b.nrrd", false}};
    EXPECT_EQ(list_directory(dir.path()), expected);
}

TEST(DirectoryListing, RootHasNoParentAndMissingFoldersThrow) {
    std::vector<DirectoryEntry> root = list_directory("/");
    ASSERT_FALSE(root.empty());
    EXPECT_NE(root.front().name, "..");
    EXPECT_THROW(list_directory("/no/such/folder"), Error);
}

}  // namespace
}  // namespace volvis::viewer
