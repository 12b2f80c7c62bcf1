#include "volvis/viewer/refinement_scheduler.h"

#include <algorithm>
#include <cmath>

#include "volvis/util/error.h"

namespace volvis::viewer {

Scene scene_at_quality(const Scene& scene, QualityLevel level) {
    Scene reduced = scene;
    auto scaled = [&](int size) {
        return std::max(1, int(std::lround(float(size) * level.resolution)));
    };
    reduced.image.width = scaled(scene.image.width);
    reduced.image.height = scaled(scene.image.height);
    reduced.sampling.step = std::min(scene.sampling.step * level.step, 100.f);
    return reduced;
}

RefinementScheduler::RefinementScheduler(Settings settings)
    : settings_(std::move(settings)) {
    if (settings_.levels.empty()) throw Error("refinement scheduler: no quality levels");
}

void RefinementScheduler::changed(double now, bool interactive) {
    ++generation_;
    completed_ = -1;
    if (interactive) last_input_ = now;
}

bool RefinementScheduler::interacting(double now) const {
    return now - last_input_ < settings_.settle_seconds;
}

int RefinementScheduler::interactive_level() const {
    if (!measured_level_) return 0;
    double measured_cost = settings_.levels[*measured_level_].cost();
    for (int level = finest(); level > 0; --level) {
        double expected = measured_ms_ * settings_.levels[level].cost() / measured_cost;
        if (expected <= settings_.frame_budget_ms) return level;
    }
    return 0;
}

std::optional<int> RefinementScheduler::next(double now) const {
    int coarse = interactive_level();
    if (interacting(now)) {
        if (completed_ >= coarse) return std::nullopt;
        return coarse;
    }
    if (completed_ == finest()) return std::nullopt;
    // Coarse first for quick feedback, then one level finer at a time.
    return completed_ < 0 ? coarse : completed_ + 1;
}

void RefinementScheduler::rendered(std::uint64_t generation, int level,
                                   double milliseconds) {
    measured_level_ = level;
    measured_ms_ = std::max(milliseconds, 1e-3);
    if (generation == generation_) completed_ = std::max(completed_, level);
}

}  // namespace volvis::viewer
