// BrickIntervals: the bricks of a MinMaxGrid that a ray's samples cross, front to back,
// as intervals of samples (in the manner of Open VKL's interval iterators). A ray that
// takes n samples at t0 + k step yields, brick after brick, the interval of k that lies
// in it; what an integrator knows of the brick (its range, its classification) tells it
// whether to sample the interval or step over it.
#pragma once

#include <algorithm>
#include <cmath>

#include "volvis/render/frame.h"
#include "volvis/render/min_max_grid.h"

namespace volvis {

struct BrickInterval {
    int brick;           // the brick's index in the grid
    int k_begin, k_end;  // the samples k_begin <= k < k_end lie in it
};

// Walks the bricks a segment crosses (Amanatides & Woo). Rounding may put a sample close
// to a face into either brick; the bricks' apron covers both.
class BrickIntervals {
  public:
    BrickIntervals(const MinMaxGrid& grid, const Segment& s, float t0, int n, float step)
        : t0_(t0), inv_step_(1.f / step), n_(n) {
        if (n == 0) return;
        bricks_ = grid.bricks();
        const float size = float(grid.brick_size());
        stride_[0] = 1, stride_[1] = bricks_.x, stride_[2] = bricks_.x * bricks_.y;
        Vec3f p = s.at(t0);
        for (int a = 0; a < 3; ++a) {
            b_[a] = std::clamp(int(std::floor(p[a] / size)), 0, bricks_[a] - 1);
            float d = s.direction[a];
            step_[a] = d > 0.f ? 1 : (d < 0.f ? -1 : 0);
            float face = float(b_[a] + (step_[a] > 0)) * size;
            t_next_[a] = (face + s.offset[a] - s.origin[a]) / d;
            t_delta_[a] = size / std::abs(d);
            // Beyond the outermost faces lies nothing to step into: positions there are
            // clamped into the outermost bricks.
            int beyond = b_[a] + step_[a];
            if (step_[a] == 0 || beyond < 0 || beyond >= bricks_[a])
                t_next_[a] = kInfinity;
            brick_ += b_[a] * stride_[a];
        }
    }

    // The next interval front to back; false once the ray's samples are all visited.
    bool next(BrickInterval& out) {
        while (k_ < n_) {
            int a = t_next_[0] < t_next_[1] ? (t_next_[0] < t_next_[2] ? 0 : 2)
                                            : (t_next_[1] < t_next_[2] ? 1 : 2);
            float before =
                (t_next_[a] - t0_) * inv_step_;  // samples before the next face
            int k_end = before >= float(n_) ? n_ : std::max(k_, int(std::ceil(before)));
            const int brick = brick_, k_begin = k_;
            k_ = std::max(k_, k_end);
            if (k_ < n_) {
                b_[a] += step_[a];
                brick_ += step_[a] * stride_[a];
                int beyond = b_[a] + step_[a];
                t_next_[a] = beyond < 0 || beyond >= bricks_[a]
                                 ? kInfinity
                                 : t_next_[a] + t_delta_[a];
            }
            if (k_end > k_begin) {
                out = {brick, k_begin, k_end};
                return true;
            }
        }
        return false;
    }

  private:
    float t0_, inv_step_;
    int n_, k_ = 0;
    Vec3i bricks_{1, 1, 1};
    int stride_[3] = {}, b_[3] = {}, step_[3] = {}, brick_ = 0;
    float t_next_[3] = {}, t_delta_[3] = {};
};

}  // namespace volvis
