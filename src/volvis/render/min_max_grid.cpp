#include "volvis/render/min_max_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "volvis/sample/filters.h"
#include "volvis/util/thread_pool.h"

namespace volvis {

namespace {

// The ranges of the bricks in the slabs [bz_begin, bz_end). Each brick's range is taken
// over its span of voxels, separably: per voxel row the range of each brick's span along
// x, per plane their ranges over each brick's span along y, and those of the planes in
// each brick's span along z; every plane is read once. A NaN makes a range [-inf, inf],
// which the later minima and maxima carry through.
template <typename T>
void brick_ranges(const Volume& volume, int B, Vec3i bricks, FilterTaps taps,
                  int bz_begin, int bz_end, LargeArray<ValueRange>& out) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const T* v = volume.data<T>();
    const Vec3i d = volume.dims();
    // Beyond the cells' corners: the taps, and a voxel for positions a hair outside.
    const int apron = (taps == FilterTaps::Cubic ? 1 : 0) + 1;
    auto span = [B, apron](int b, int n, int& lo, int& hi) {
        lo = std::max(b * B - apron, 0);
        hi = std::min((b + 1) * B + apron, n - 1);
    };
    auto merge = [](ValueRange a, ValueRange b) {
        return ValueRange{std::min(a.min, b.min), std::max(a.max, b.max)};
    };
    const std::size_t per_slab = std::size_t(bricks.x) * std::size_t(bricks.y);
    std::fill(out.begin() + std::ptrdiff_t(per_slab) * bz_begin,
              out.begin() + std::ptrdiff_t(per_slab) * bz_end, ValueRange{kInf, -kInf});
    std::vector<ValueRange> along_x(std::size_t(d.y) * std::size_t(bricks.x));
    std::vector<ValueRange> along_xy(per_slab);
    int first_plane, last_plane, unused;
    span(bz_begin, d.z, first_plane, unused);
    span(bz_end - 1, d.z, unused, last_plane);
    for (int z = first_plane; z <= last_plane; ++z) {
        for (int y = 0; y < d.y; ++y) {
            const T* row = v + volume.index(0, y, z);
            for (int bx = 0; bx < bricks.x; ++bx) {
                int x0, x1;
                span(bx, d.x, x0, x1);
                T lo = row[x0], hi = lo;
                bool nan = false;
                for (int x = x0; x <= x1; ++x) {
                    lo = std::min(lo, row[x]);
                    hi = std::max(hi, row[x]);
                    if constexpr (std::is_floating_point_v<T>) nan |= row[x] != row[x];
                }
                along_x[std::size_t(y) * bricks.x + bx] =
                    nan ? ValueRange{-kInf, kInf} : ValueRange{float(lo), float(hi)};
            }
        }
        for (int by = 0; by < bricks.y; ++by) {
            int y0, y1;
            span(by, d.y, y0, y1);
            for (int bx = 0; bx < bricks.x; ++bx) {
                ValueRange r = along_x[std::size_t(y0) * bricks.x + bx];
                for (int y = y0 + 1; y <= y1; ++y)
                    r = merge(r, along_x[std::size_t(y) * bricks.x + bx]);
                along_xy[std::size_t(by) * bricks.x + bx] = r;
            }
        }
        // The slabs whose span holds plane z.
        for (int bz = std::max(bz_begin, (z - apron) / B - 1);
             bz < std::min(bz_end, (z + apron) / B + 1); ++bz) {
            int z0, z1;
            span(bz, d.z, z0, z1);
            if (z < z0 || z > z1) continue;
            ValueRange* slab = &out[per_slab * std::size_t(bz)];
            for (std::size_t i = 0; i < per_slab; ++i)
                slab[i] = merge(slab[i], along_xy[i]);
        }
    }
}

}  // namespace

LargeArray<std::uint8_t> brick_distances(Vec3i dims, std::span<const std::uint8_t> stop) {
    constexpr int K = kFarthestBrick;
    // The Chebyshev distance is separable: per axis, each cell takes the smallest
    // max(|o|, distance so far at offset o along the axis). Only |o| < K can lower a
    // distance of at most K; each offset is a pass over contiguous runs of cells, which
    // the compiler vectorises. The passes along x and y stay within a plane of cells and
    // those along z within a block of columns, small enough for the caches, and the
    // planes and the blocks are shared out among the cores.
    auto relax = [](std::uint8_t* out, const std::uint8_t* in, std::ptrdiff_t count,
                    std::uint8_t offset) {
        for (std::ptrdiff_t i = 0; i < count; ++i)
            out[i] = std::min(out[i], std::max(offset, in[i]));
    };
    const std::ptrdiff_t nx = dims.x, ny = dims.y, plane = nx * ny;
    LargeArray<std::uint8_t> in_plane(stop.size());
    parallel_ranges(dims.z, [&](int z0, int z1) {
        // Along x the rows are short: they are laid end to end with K - 1 cells of 255 on
        // either side, which never lower a distance, so that each offset is one pass.
        const std::ptrdiff_t pad = K - 1, width = nx + 2 * pad;
        std::vector<std::uint8_t> padded(std::size_t(ny * width), 255), relaxed, along_x;
        for (int z = z0; z < z1; ++z) {
            const std::ptrdiff_t first_cell = z * plane;
            for (std::ptrdiff_t y = 0; y < ny; ++y)
                for (std::ptrdiff_t x = 0; x < nx; ++x)
                    padded[std::size_t(y * width + pad + x)] =
                        stop[std::size_t(first_cell + y * nx + x)] ? 0 : K;
            relaxed = padded;
            for (int o = -(K - 1); o <= K - 1; ++o)
                if (o != 0)
                    relax(relaxed.data() + pad, padded.data() + pad + o,
                          ny * width - 2 * pad, std::uint8_t(std::abs(o)));
            std::uint8_t* out = in_plane.data() + first_cell;
            for (std::ptrdiff_t y = 0; y < ny; ++y)
                std::copy_n(relaxed.data() + y * width + pad, nx, out + y * nx);
            // Along y whole rows are contiguous.
            along_x.assign(out, out + plane);
            for (int o = -(K - 1); o <= K - 1; ++o) {
                if (o == 0 || std::abs(o) >= ny) continue;
                const std::ptrdiff_t first = std::max(0, -o), last = std::min(ny, ny - o);
                relax(out + first * nx, along_x.data() + (first + o) * nx,
                      (last - first) * nx, std::uint8_t(std::abs(o)));
            }
        }
    });
    // Along z the planes' cells are contiguous: each block of columns is relaxed over
    // all offsets and planes while it is in the cache.
    LargeArray<std::uint8_t> distance = in_plane;
    constexpr std::ptrdiff_t kColumns = 256;
    const std::ptrdiff_t nz = dims.z, blocks = (plane + kColumns - 1) / kColumns;
    parallel_ranges(int(blocks), [&](int b0, int b1) {
        for (std::ptrdiff_t c0 = b0 * kColumns; c0 < std::min(b1 * kColumns, plane);
             c0 += kColumns) {
            const std::ptrdiff_t columns = std::min(kColumns, plane - c0);
            for (int o = -(K - 1); o <= K - 1; ++o) {
                if (o == 0 || std::abs(o) >= nz) continue;
                const std::ptrdiff_t first = std::max(0, -o), last = std::min(nz, nz - o);
                for (std::ptrdiff_t z = first; z < last; ++z)
                    relax(distance.data() + z * plane + c0,
                          in_plane.data() + (z + o) * plane + c0, columns,
                          std::uint8_t(std::abs(o)));
            }
        }
    });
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
