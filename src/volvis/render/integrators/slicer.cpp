// The slicer: the volume's values on the plane through the view target that faces the
// viewer, in grey over the volume's range or through the transfer function.
#include "volvis/render/integrators/integrators.h"
#include "volvis/render/ray_integrator.h"
#include "volvis/render/tile_renderer.h"

namespace volvis {

namespace {

template <typename Filter>
class SlicerIntegrator : public RayIntegrator<Filter> {
    using Base = RayIntegrator<Filter>;
    using Base::f_;
    using Base::filter_;
    using Base::map_value;

  public:
    using RowState = NoRowState;
    using Base::Base;

    bool uses_packets() const { return this->packets(); }

    // Each lane traced as trace() traces its ray: what the packets share is the rays'
    // setup, made for all lanes at once with the arithmetic of a single ray's.
    template <int Count>
    void trace_packets(const Packet* p, int, const int*, int, RowState*,
                       Pixel* const* out, RenderStats& stats) const {
        for (int i = 0; i < Count; ++i)
            for (int lane = 0; lane < simd::kLanes; ++lane)
                out[i][lane] =
                    p[i].hit[lane] ? trace(p[i].segment(lane), 0, 0, stats) : Pixel{};
    }

    Pixel trace(const Segment& s, int, int, RenderStats& stats) const {
        // The plane through the view target facing the viewer.
        Vec3f forward = f_.camera.forward();
        Ray ray{s.origin / f_.inv_spacing, -s.to_eye};
        float t =
            dot(f_.camera.target() - ray.origin, forward) / dot(ray.direction, forward);
        if (!(t >= s.t_enter && t <= s.t_exit)) return {};
        ++stats.samples;
        return {map_value(filter_(s.at(t)), f_.scene.slicer.use_transfer_function), t};
    }
};

}  // namespace

void render_slicer(const Frame& frame, const Volume& volume, Image& image,
                   const RenderOptions& options, RenderStats& stats) {
    render_with_filter<SlicerIntegrator>(frame, volume, image, options, stats);
}

}  // namespace volvis
