// OverwriteGuard: the viewer's Save buttons never replace a file silently. Their paths
// start as default names (scene.json, screenshot.png) that the user may never have
// chosen, so saving over a file that exists takes a second click on the same path, the
// first one only warning.
#pragma once

#include <string>

namespace volvis::viewer {

class OverwriteGuard {
  public:
    // True if saving to `path` may go ahead: no file is there, or this is the second
    // request in a row for it. Otherwise false, with warning() saying what a second
    // request would replace.
    bool allow(const std::string& path);
    const std::string& warning() const { return warning_; }

  private:
    std::string pending_;  // the existing file the last refused request named
    std::string warning_;
};

}  // namespace volvis::viewer
