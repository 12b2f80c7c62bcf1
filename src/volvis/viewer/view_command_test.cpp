#include <gtest/gtest.h>

#include <cstdlib>

#include "test_support.h"

namespace volvis {
namespace {

TEST(ViewCommand, WithoutADisplayExitsWithOneLineSuggestingRender) {
    ::unsetenv("DISPLAY");
    ::unsetenv("WAYLAND_DISPLAY");
    testing::CommandResult r = testing::run_volvis("view builtin:sphere:8");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err,
              "volvis: view: cannot open a window (no display); use `volvis render` to "
              "render to a PNG without a display\n");
}

}  // namespace
}  // namespace volvis
