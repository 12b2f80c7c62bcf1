// Compositing through a 2D transfer function over value and gradient magnitude
// (Kniss et al. 2002), front to back, shaded and enhanced like 1D compositing.
#include "volvis/render/integrators/integrators.h"
#include "volvis/render/ray_integrator.h"
#include "volvis/render/tile_renderer.h"

namespace volvis {

namespace {

template <typename Filter>
class TransferFunction2DIntegrator : public RayIntegrator<Filter> {
    using Base = RayIntegrator<Filter>;
    using Base::accumulate;
    using Base::f_;
    using Base::filter_;
    using Base::first_sample;
    using Base::flat_normal;
    using Base::gradient;
    using Base::intervals;
    using Base::sample_count;

  public:
    using RowState = NoRowState;
    using Base::Base;

    Pixel trace(const Segment& s, int px, int py, RenderStats& stats) const {
        const float t0 = first_sample(s, px, py);
        const ShadingSettings& shading = f_.scene.shading;
        float threshold = f_.scene.sampling.early_termination;
        Pixel out = this->start_pixel(px, py);
        std::uint64_t taken = 0;
        BrickIntervals bricks = intervals(s, t0, sample_count(s, t0));
        auto march = [&] {
            for (BrickInterval b; bricks.next(b);) {
                if (!f_.bricks->visible[std::size_t(b.brick)]) continue;
                for (int k = b.k_begin; k < b.k_end; ++k) {
                    if (out.color.a >= threshold) return;
                    ++taken;
                    float t = t0 + k * f_.step;
                    Vec3f p = s.at(t);
                    Vec3f g = gradient(p);
                    const Rgba& c = f_.lut2d.lookup(filter_(p), length(g));
                    if (c.a <= 0.f) continue;
                    float alpha = std::min(
                        c.a * enhancement_factor(shading, g, f_.max_gradient, s.to_eye),
                        1.f);
                    // A flat cut face's normal is a unit vector, significant whatever
                    // the volume.
                    const Vec3f flat = flat_normal(s, k);
                    const bool flat_face = flat != Vec3f{};
                    accumulate(out, t,
                               shade(shading, c.rgb(), flat_face ? flat : g,
                                     flat_face ? 0.f : f_.max_gradient, s.to_eye,
                                     this->to_light_),
                               correct_opacity(alpha, f_.step_ratio));
                }
            }
        };
        march();
        stats.samples += taken;
        return out;
    }
};

}  // namespace

void render_transfer_function_2d(const Frame& frame, const Volume& volume, Image& image,
                                 const RenderOptions& options, RenderStats& stats) {
    render_with_filter<TransferFunction2DIntegrator>(frame, volume, image, options,
                                                     stats);
}

}  // namespace volvis
