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

int full_quality_frames(const Scene& scene) {
    return scene.mode == RenderMode::PathTrace ? scene.pathtrace.samples : 1;
}

RefinementScheduler::RefinementScheduler(Settings settings)
    : settings_(std::move(settings)) {
    if (settings_.levels.empty()) throw Error("refinement scheduler: no quality levels");
}

void RefinementScheduler::changed(double now, bool interactive, int frames) {
    ++generation_;
    completed_ = -1;
    frames_ = frames, full_frames_ = 0;
    if (interactive) last_input_ = now;
}

bool RefinementScheduler::interacting(double now) const {
    return now - last_input_ < settings_.settle_seconds;
}

int RefinementScheduler::finest_within(double limit_ms) const {
    for (int level = finest(); level > 0; --level)
        if (*ms_per_cost_ * settings_.levels[level].cost() <= limit_ms) return level;
    return 0;
}

std::optional<int> RefinementScheduler::next(double now) const {
    int coarse = interactive_level();
    if (interacting(now)) {
        if (completed_ >= coarse) return std::nullopt;
        return coarse;
    }
    if (refined()) return std::nullopt;
    // Coarse first for quick feedback, then one level finer at a time.
    return completed_ < 0 ? coarse : std::min(completed_ + 1, finest());
}

void RefinementScheduler::rendered(std::uint64_t generation, int level,
                                   double milliseconds) {
    double ms_per_cost = std::max(milliseconds, 1e-3) / settings_.levels[level].cost();
    double budget = settings_.frame_budget_ms;
    if (!ms_per_cost_) {
        ms_per_cost_ = ms_per_cost;
        interactive_level_ = finest_within(budget);
    } else {
        *ms_per_cost_ += settings_.smoothing * (ms_per_cost - *ms_per_cost_);
        double expected = *ms_per_cost_ * settings_.levels[interactive_level_].cost();
        if (expected > budget * (1.0 + settings_.hysteresis))
            interactive_level_ = finest_within(budget);
        else
            interactive_level_ = std::max(
                interactive_level_, finest_within(budget * (1.0 - settings_.hysteresis)));
    }
    if (generation != generation_) return;
    completed_ = std::max(completed_, level);
    full_frames_ += level == finest();
}

}  // namespace volvis::viewer
