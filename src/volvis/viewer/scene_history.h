// SceneHistory: undo and redo over the scenes a user makes. The viewer reports its scene
// every frame; each change becomes one step, except that the changes of one gesture (a
// drag, a slider held) coalesce into a single step, so one undo takes back the whole drag.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "volvis/scene/scene.h"

namespace volvis::viewer {

class SceneHistory {
  public:
    // Forgets every step; `scene` is the state undo returns to at the end.
    void reset(const Scene& scene);

    // The scene now. `gesture` is true while the input that changes it continues (the
    // mouse held on a plot, a slider or the view): changes while it stays true join the
    // step the gesture started. A change made anew drops the steps undone before it.
    void record(const Scene& scene, bool gesture);

    // The scene before the last step (or after the last one undone), which becomes the
    // current state; none if there is nothing to undo (redo).
    std::optional<Scene> undo();
    std::optional<Scene> redo();

    bool can_undo() const { return !undo_.empty(); }
    bool can_redo() const { return !redo_.empty(); }

    // Steps kept at most; the oldest are dropped beyond it.
    static constexpr std::size_t kMaxSteps = 500;

  private:
    Scene current_;
    std::vector<Scene> undo_, redo_;  // the newest at the back
    bool gesture_open_ = false;       // the last step belongs to a gesture in progress
};

}  // namespace volvis::viewer
