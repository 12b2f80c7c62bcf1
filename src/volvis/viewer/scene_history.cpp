#include "volvis/viewer/scene_history.h"

namespace volvis::viewer {

void SceneHistory::reset(const Scene& scene) {
    current_ = scene;
    undo_.clear();
    redo_.clear();
    gesture_open_ = false;
}

void SceneHistory::record(const Scene& scene, bool gesture) {
    if (scene != current_) {
        if (!gesture_open_) {
            undo_.push_back(current_);
            if (undo_.size() > kMaxSteps) undo_.erase(undo_.begin());
        }
        redo_.clear();
        current_ = scene;
        gesture_open_ = gesture;
    }
    if (!gesture) gesture_open_ = false;
}

std::optional<Scene> SceneHistory::undo() {
    if (undo_.empty()) return std::nullopt;
    redo_.push_back(current_);
    current_ = undo_.back();
    undo_.pop_back();
    gesture_open_ = false;
    return current_;
}

std::optional<Scene> SceneHistory::redo() {
    if (redo_.empty()) return std::nullopt;
    undo_.push_back(current_);
    current_ = redo_.back();
    redo_.pop_back();
    gesture_open_ = false;
    return current_;
}

}  // namespace volvis::viewer
