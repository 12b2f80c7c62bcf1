// render(): a pure function from a volume, what is derived from it (Accelerator,
// BrickClassification) and a scene to an image. The same inputs give the same pixels
// whatever the thread count, because each pixel's work depends only on itself. Callers
// that render many frames of a volume keep the derived data between frames
// (FrameCache); a single frame can be rendered from the volume alone.
#pragma once

#include <memory>

#include "volvis/render/accelerator.h"
#include "volvis/render/brick_classification.h"
#include "volvis/render/image.h"
#include "volvis/render/render_options.h"
#include "volvis/scene/resolve_scene.h"
#include "volvis/scene/scene.h"

namespace volvis {

// The classification of the volume's bricks that render() needs for `scene` and
// `options` (which may turn empty-space skipping off). `accelerator` must be prepared
// for the scene. `previous`, the classification of the caller's last frame, is taken
// over where it was made alike (see classify(const Frame&, ...)).
std::shared_ptr<const BrickClassification> classify(
    const Accelerator& accelerator, const Scene& scene, const RenderOptions& options = {},
    std::shared_ptr<const BrickClassification> previous = nullptr);

// `accelerator` must be prepared for the scene and `classification` made by classify()
// for the same scene and options; Error otherwise.
Image render(const Accelerator& accelerator, const BrickClassification& classification,
             const Scene& scene, const RenderOptions& options = {},
             RenderStats* stats = nullptr);

// One frame from the volume alone: prepares, classifies and renders, keeping nothing.
Image render(std::shared_ptr<const Volume> volume, const Scene& scene,
             const RenderOptions& options = {}, RenderStats* stats = nullptr);

// Gives the pixels of an image of MIP maxima (RenderOptions::mip_values) the colours MIP
// gives them for the resolved scene, the maxima mapped over `range` (the whole volume's,
// for parts): what compositing parts by maximum ends with.
void color_mip_values(Image& image, const Scene& scene, ValueRange range);

// What a caller keeps between frames of one volume: the accelerator and the last
// frame's classification, which the next frame takes over where it classifies alike (a
// turning camera). Its render() prepares what the scene needs and then renders; its
// stats time all of it.
class FrameCache {
  public:
    explicit FrameCache(std::shared_ptr<const Volume> volume,
                        VoxelPairsPolicy pairs = VoxelPairsPolicy::WhereTheyPay)
        : accelerator_(std::move(volume), pairs) {}

    const Volume& volume() const { return accelerator_.volume(); }
    const std::shared_ptr<const Volume>& shared_volume() const {
        return accelerator_.shared_volume();
    }
    // For callers that build parts of it ahead of the first frame.
    Accelerator& accelerator() { return accelerator_; }

    Image render(const Scene& scene, const RenderOptions& options = {},
                 RenderStats* stats = nullptr);

  private:
    Accelerator accelerator_;
    std::shared_ptr<const BrickClassification> classification_;
};

}  // namespace volvis
