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

// The cell masks of visible_cells() for the bricks in the slabs [bz_begin, bz_end).
template <typename T>
void cell_masks(const Volume& volume, FilterTaps taps, const MinMaxGrid& grid,
                const std::vector<std::uint8_t>& candidate, float overshoot,
                const std::function<bool(ValueRange)>& shows, int bz_begin, int bz_end,
                std::vector<std::uint32_t>& out) {
    constexpr int B = MinMaxGrid::kFineBrick;
    static_assert(B * B * B == 64, "two 32-bit words per brick");
    // A cell c reads the voxels [c - before, c - before + width) along each axis.
    const int before = taps == FilterTaps::Cubic ? 1 : 0;
    const int width = taps == FilterTaps::Cubic ? 4 : 2;
    const int span = B + width - 1;  // the voxels a brick's cells read, per axis
    constexpr int kSpan = B + 3;
    const T* v = volume.data<T>();
    const Vec3i d = volume.dims();
    const Vec3i bricks = grid.bricks();
    // The voxels, then their ranges over `width` neighbours along x, then y, then z.
    float voxels[kSpan][kSpan][kSpan];
    float lo_x[kSpan][kSpan][B], hi_x[kSpan][kSpan][B];
    float lo_y[kSpan][B][B], hi_y[kSpan][B][B];
    for (int bz = bz_begin; bz < bz_end; ++bz)
        for (int by = 0; by < bricks.y; ++by)
            for (int bx = 0; bx < bricks.x; ++bx) {
                const int b = grid.index(bx, by, bz);
                if (!candidate[std::size_t(b)]) continue;
                std::uint32_t* words = &out[2 * std::size_t(b)];
                const ValueRange r = grid.range(b);
                if (!std::isfinite(r.max - r.min)) {
                    words[0] = words[1] = ~std::uint32_t(0);
                    continue;
                }
                auto voxel_at = [&](int brick, int i, int axis) {
                    return std::clamp(brick * B - before + i, 0, d[axis] - 1);
                };
                for (int k = 0; k < span; ++k)
                    for (int j = 0; j < span; ++j) {
                        const T* row =
                            v + volume.index(0, voxel_at(by, j, 1), voxel_at(bz, k, 2));
                        for (int i = 0; i < span; ++i)
                            voxels[k][j][i] = float(row[voxel_at(bx, i, 0)]);
                    }
                for (int k = 0; k < span; ++k)
                    for (int j = 0; j < span; ++j)
                        for (int c = 0; c < B; ++c) {
                            float lo = voxels[k][j][c], hi = lo;
                            for (int t = 1; t < width; ++t) {
                                lo = std::min(lo, voxels[k][j][c + t]);
                                hi = std::max(hi, voxels[k][j][c + t]);
                            }
                            lo_x[k][j][c] = lo, hi_x[k][j][c] = hi;
                        }
                for (int k = 0; k < span; ++k)
                    for (int cy = 0; cy < B; ++cy)
                        for (int cx = 0; cx < B; ++cx) {
                            float lo = lo_x[k][cy][cx], hi = hi_x[k][cy][cx];
                            for (int t = 1; t < width; ++t) {
                                lo = std::min(lo, lo_x[k][cy + t][cx]);
                                hi = std::max(hi, hi_x[k][cy + t][cx]);
                            }
                            lo_y[k][cy][cx] = lo, hi_y[k][cy][cx] = hi;
                        }
                words[0] = words[1] = 0;
                for (int cz = 0; cz < B; ++cz)
                    for (int cy = 0; cy < B; ++cy)
                        for (int cx = 0; cx < B; ++cx) {
                            float lo = lo_y[cz][cy][cx], hi = hi_y[cz][cy][cx];
                            for (int t = 1; t < width; ++t) {
                                lo = std::min(lo, lo_y[cz + t][cy][cx]);
                                hi = std::max(hi, hi_y[cz + t][cy][cx]);
                            }
                            if (shows(widened({lo, hi}, overshoot))) {
                                const int bit = cx + B * (cy + B * cz);
                                words[bit / 32] |= std::uint32_t(1) << (bit % 32);
                            }
                        }
            }
}

}  // namespace

std::vector<std::uint32_t> visible_cells(const Volume& volume, FilterTaps taps,
                                         const MinMaxGrid& grid,
                                         const std::vector<std::uint8_t>& candidate,
                                         float overshoot,
                                         const std::function<bool(ValueRange)>& shows) {
    std::vector<std::uint32_t> words(2 * std::size_t(grid.brick_count()), 0);
    parallel_ranges(grid.bricks().z, [&](int z0, int z1) {
        visit_voxel_type(volume.type(), [&](auto tag) {
            cell_masks<decltype(tag)>(volume, taps, grid, candidate, overshoot, shows, z0,
                                      z1, words);
        });
    });
    return words;
}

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
