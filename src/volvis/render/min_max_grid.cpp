#include "volvis/render/min_max_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "volvis/sample/filters.h"
#include "volvis/util/thread_pool.h"

namespace volvis {

namespace {

template <typename T>
void brick_ranges(const Volume& volume, int B, Vec3i bricks, FilterTaps taps,
                  int bz_begin, int bz_end, std::vector<ValueRange>& out) {
    const T* v = volume.data<T>();
    const Vec3i d = volume.dims();
    // Beyond the cells' corners: the taps, and a voxel for positions a hair outside.
    const int apron = (taps == FilterTaps::Cubic ? 1 : 0) + 1;
    auto span = [B, apron](int b, int n, int& lo, int& hi) {
        lo = std::max(b * B - apron, 0);
        hi = std::min((b + 1) * B + apron, n - 1);
    };
    for (int bz = bz_begin; bz < bz_end; ++bz)
        for (int by = 0; by < bricks.y; ++by)
            for (int bx = 0; bx < bricks.x; ++bx) {
                int x0, x1, y0, y1, z0, z1;
                span(bx, d.x, x0, x1), span(by, d.y, y0, y1), span(bz, d.z, z0, z1);
                T lo = v[volume.index(x0, y0, z0)], hi = lo;
                bool nan = false;
                for (int z = z0; z <= z1; ++z)
                    for (int y = y0; y <= y1; ++y) {
                        const T* row = v + volume.index(0, y, z);
                        for (int x = x0; x <= x1; ++x) {
                            lo = std::min(lo, row[x]);
                            hi = std::max(hi, row[x]);
                            if constexpr (std::is_floating_point_v<T>)
                                nan |= row[x] != row[x];
                        }
                    }
                constexpr float kInf = std::numeric_limits<float>::infinity();
                out[std::size_t(bx + bricks.x * (by + bricks.y * bz))] =
                    nan ? ValueRange{-kInf, kInf} : ValueRange{float(lo), float(hi)};
            }
}

}  // namespace

std::vector<std::uint8_t> brick_distances(Vec3i dims,
                                          const std::vector<std::uint8_t>& stop) {
    constexpr int K = kFarthestBrick;
    std::vector<std::uint8_t> distance(stop.size()), previous;
    for (std::size_t c = 0; c < stop.size(); ++c) distance[c] = stop[c] ? 0 : K;
    // The Chebyshev distance is separable: per axis, each cell takes the smallest
    // max(|o|, distance so far at offset o along the axis). Only |o| < K can lower a
    // distance of at most K; each offset is one pass over contiguous runs of cells, which
    // the compiler vectorises.
    const std::ptrdiff_t stride[3] = {1, dims.x, std::ptrdiff_t(dims.x) * dims.y};
    auto relax = [](std::uint8_t* out, const std::uint8_t* in, std::ptrdiff_t count,
                    std::uint8_t offset) {
        for (std::ptrdiff_t i = 0; i < count; ++i)
            out[i] = std::min(out[i], std::max(offset, in[i]));
    };
    // Along x the rows are short: they are laid end to end with K - 1 cells of 255 on
    // either side, which never lower a distance, so that each offset is one pass.
    {
        const std::ptrdiff_t pad = K - 1, width = dims.x + 2 * pad;
        const std::ptrdiff_t rows = std::ptrdiff_t(dims.y) * dims.z;
        std::vector<std::uint8_t> padded(std::size_t(rows * width), 255);
        for (std::ptrdiff_t row = 0; row < rows; ++row)
            std::copy_n(distance.data() + row * dims.x, dims.x,
                        padded.data() + row * width + pad);
        std::vector<std::uint8_t> relaxed = padded;
        for (int o = -(K - 1); o <= K - 1; ++o)
            if (o != 0)
                relax(relaxed.data() + pad, padded.data() + pad + o,
                      rows * width - 2 * pad, std::uint8_t(std::abs(o)));
        for (std::ptrdiff_t row = 0; row < rows; ++row)
            std::copy_n(relaxed.data() + row * width + pad, dims.x,
                        distance.data() + row * dims.x);
    }
    // Along y and z whole rows or planes are contiguous.
    for (int axis = 1; axis < 3; ++axis) {
        previous = distance;
        const int n = dims[axis];
        for (int o = -(K - 1); o <= K - 1; ++o) {
            if (o == 0 || std::abs(o) >= n) continue;
            // The cells c along the axis whose neighbour c + o exists.
            const int first = std::max(0, -o), last = std::min(n, n - o);
            const std::ptrdiff_t run = stride[axis];
            const std::ptrdiff_t outer = axis == 1 ? dims.z : 1;
            for (std::ptrdiff_t u = 0; u < outer; ++u) {
                std::ptrdiff_t base = u * stride[axis] * n;
                relax(distance.data() + base + first * run,
                      previous.data() + base + (first + o) * run, (last - first) * run,
                      std::uint8_t(std::abs(o)));
            }
        }
    }
    return distance;
}

MinMaxGrid::MinMaxGrid(const Volume& volume, FilterTaps taps, int brick_size)
    : brick_size_(brick_size) {
    for (int a = 0; a < 3; ++a)
        bricks_[a] = (std::max(volume.dims()[a] - 1, 1) + brick_size - 1) / brick_size;
    ranges_.resize(std::size_t(brick_count()));
    parallel_ranges(bricks_.z, [&](int z0, int z1) {
        visit_voxel_type(volume.type(), [&](auto tag) {
            brick_ranges<decltype(tag)>(volume, brick_size, bricks_, taps, z0, z1,
                                        ranges_);
        });
    });
}

MinMaxGrid MinMaxGrid::unbounded() {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    MinMaxGrid grid;
    grid.brick_size_ = 1 << 30;  // larger than any volume
    grid.bricks_ = {1, 1, 1};
    grid.ranges_ = {{-kInf, kInf}};
    return grid;
}

float cubic_overshoot(float a) {
    // The weights sum to 1 on each axis, so with S the largest sum of their magnitudes the
    // positive 3D weights sum to at most (S^3 + 1) / 2, which bounds the overshoot by
    // (S^3 - 1) / 2 of the range. S is found by sampling the fraction finely; the kernel is
    // smooth, so a small margin covers the points between.
    const KeysKernel kernel{a};
    float s = 1.f;
    for (int i = 0; i <= 1024; ++i) {
        float w[4];
        kernel.weights(float(i) / 1024.f, w);
        s = std::max(s,
                     std::abs(w[0]) + std::abs(w[1]) + std::abs(w[2]) + std::abs(w[3]));
    }
    s *= 1.001f;
    return 0.5f * (s * s * s - 1.f);
}

}  // namespace volvis
