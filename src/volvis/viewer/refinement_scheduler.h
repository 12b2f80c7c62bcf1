// RefinementScheduler: decides at which quality the viewer renders next. While the user
// drags or edits, it picks the finest level expected to keep the frame budget (30 frames a
// second by default); once input has stopped for a moment it refines level by level up to
// full quality. The expectation is a moving average of measured frame times, and the level
// changes only once it is clearly outside the budget, so that noisy frame times do not flip
// the level back and forth during a drag. Time is passed in (seconds on any steady clock),
// so it is testable.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "volvis/scene/scene.h"

namespace volvis::viewer {

// A reduced-quality rendering: the image scaled by `resolution` (fewer rays), the volume
// at resolution level `volume_level` (0 the volume itself, 1 a copy of half its size
// along each axis: LoadedVolume) and the sample step, in voxels of that level, multiplied
// by `step` (fewer samples per ray).
struct QualityLevel {
    float resolution = 1.f;  // (0, 1]
    float step = 1.f;        // >= 1
    int volume_level = 0;    // 0 or 1
    // Relative cost: proportional to rays times samples per ray; a voxel of level 1 is
    // twice as long as one of level 0, so its rays take half the samples.
    float cost() const {
        return resolution * resolution / (step * float(1 << volume_level));
    }
};

// `scene` (resolved: a non-zero image size) at `level`'s image size and step: at least one
// pixel each way, the step kept within what scene files allow. The volume level is the
// caller's to apply (level_job in loaded_volume.h).
Scene scene_at_quality(const Scene& scene, QualityLevel level);

// The frames at full quality that complete `scene`: path tracing adds a sample per pixel
// with each (RenderWorker), the other modes take one.
int full_quality_frames(const Scene& scene);

class RefinementScheduler {
  public:
    struct Settings {
        // Coarsest first; the last is full quality. The coarse levels render the volume
        // of half the size, whose samples cost about as much as the full volume's but
        // are half as many along a ray.
        std::vector<QualityLevel> levels{
            {0.125f, 2.f, 1}, {0.25f, 1.f, 1}, {0.5f, 1.f, 1}, {1.f, 1.f, 0}};
        double frame_budget_ms = 1000.0 / 30.0;
        // Input counts as ongoing until it has been still this long.
        double settle_seconds = 0.15;
        // The weight of the newest frame in the exponential moving average of frame times.
        double smoothing = 0.2;
        // The interactive level turns coarser once its expected time exceeds the budget by
        // this fraction, and finer once the finer level's is this fraction under it.
        double hysteresis = 0.25;
    };

    RefinementScheduler() : RefinementScheduler(Settings{}) {}
    explicit RefinementScheduler(Settings settings);

    // The scene changed at time `now`; `interactive` if the change came from input in
    // progress (a drag, a slider held), which keeps the quality coarse until it settles.
    // `frames` frames at full quality complete it (full_quality_frames()).
    void changed(double now, bool interactive, int frames = 1);
    // The level to render the current scene at next, or none while nothing better is due:
    // once settled, each coarse level once and the finest until `frames` are done.
    std::optional<int> next(double now) const;
    // The frames at full quality rendered for the current scene.
    int full_frames() const { return full_frames_; }
    // A frame of scene version `generation` at `level` took `milliseconds`. Frames of
    // older versions still teach the scheduler how long a level takes.
    void rendered(std::uint64_t generation, int level, double milliseconds);

    std::uint64_t generation() const { return generation_; }
    bool refined() const { return completed_ == finest() && full_frames_ >= frames_; }
    bool interacting(double now) const;
    const QualityLevel& level(int index) const { return settings_.levels[index]; }
    int finest() const { return int(settings_.levels.size()) - 1; }
    // The level to render at during input: the finest whose expected time fits the frame
    // budget, within the hysteresis (the coarsest before anything has been measured).
    int interactive_level() const { return interactive_level_; }

  private:
    Settings settings_;
    std::uint64_t generation_ = 0;
    int completed_ = -1;  // finest level rendered for the current generation
    int frames_ = 1, full_frames_ = 0;  // at full quality: wanted, and rendered
    double last_input_ = -1e300;
    // The finest level whose expected time is at most `limit_ms` (the coarsest if none).
    int finest_within(double limit_ms) const;

    // Milliseconds per unit of QualityLevel::cost(), averaged over the frames measured.
    std::optional<double> ms_per_cost_;
    int interactive_level_ = 0;
};

}  // namespace volvis::viewer
