#include "volvis/render/min_max_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "volvis/util/thread_pool.h"

namespace volvis {

namespace {

// The cells of brick b and one more on either side along an axis of n cells: [lo, hi].
void brick_span(int b, int B, int n, int& lo, int& hi) {
    lo = std::max(b * B - 1, 0);
    hi = std::min((b + 1) * B, n - 1);
}

// Only floating-point voxels can be NaN; these minima and maxima keep a NaN.
template <typename T>
T lower(T a, T b) {
    if constexpr (std::is_floating_point_v<T>) return (b < a || b != b) ? b : a;
    return std::min(a, b);
}
template <typename T>
T upper(T a, T b) {
    if constexpr (std::is_floating_point_v<T>) return (b > a || b != b) ? b : a;
    return std::max(a, b);
}

// brick_ranges() for tri-linear (and nearest) reconstruction, straight from the voxels:
// cells reconstruct to within the range of their corners, so a brick's range is that of
// the voxels its cells and those around them have as corners, the box [lo, hi + 1] of
// brick_span() per axis (clamped into the volume, as the filters clamp). The same values
// as the cell ranges give, in one pass that reads each row of voxels (B + 3) / B times:
// per slab of bricks and row of voxels the minimum and maximum over the slab's planes,
// merged into the one or two rows of bricks that span the row, each reduced along x
// once it is complete. A NaN makes its brick's range [-inf, inf], as it does its cells'.
template <typename T>
void corner_brick_ranges(const Volume& volume, int B, Vec3i bricks, int bz_begin,
                         int bz_end, LargeArray<ValueRange>& out) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const Vec3i dims = volume.dims(), cells = CellRanges::cells(dims);
    const std::size_t nx = std::size_t(dims.x), plane = nx * std::size_t(dims.y);
    // The voxels of brick b along an axis: [first, last].
    auto voxels = [&](int b, int axis, int& first, int& last) {
        brick_span(b, B, cells[axis], first, last);
        last = std::min(last + 1, dims[axis] - 1);
    };
    std::vector<T> row_lo(nx), row_hi(nx);
    // The minima and maxima of the rows of bricks being merged, brick row `by` in slot
    // `by % 2`: a row of voxels lies in the spans of at most two, B + 3 voxels long and B
    // apart.
    std::vector<T> brick_row_lo[2] = {std::vector<T>(nx), std::vector<T>(nx)};
    std::vector<T> brick_row_hi[2] = {std::vector<T>(nx), std::vector<T>(nx)};
    for (int bz = bz_begin; bz < bz_end; ++bz) {
        int z0, z1;
        voxels(bz, 2, z0, z1);
        for (int y = 0; y < dims.y; ++y) {
            const T* first =
                volume.data<T>() + std::size_t(z0) * plane + std::size_t(y) * nx;
            std::copy_n(first, nx, row_lo.begin());
            std::copy_n(first, nx, row_hi.begin());
            for (int z = z0 + 1; z <= z1; ++z) {
                const T* __restrict v =
                    volume.data<T>() + std::size_t(z) * plane + std::size_t(y) * nx;
                T* __restrict lo = row_lo.data();
                T* __restrict hi = row_hi.data();
                for (std::size_t x = 0; x < nx; ++x)
                    lo[x] = lower(lo[x], v[x]), hi[x] = upper(hi[x], v[x]);
            }
            // The rows of bricks whose span can hold row y.
            const int by_last = std::min((y + 1) / B, bricks.y - 1);
            for (int by = std::max((y - 1) / B - 1, 0); by <= by_last; ++by) {
                int y0, y1;
                voxels(by, 1, y0, y1);
                if (y < y0 || y > y1) continue;
                T* __restrict lo = brick_row_lo[by % 2].data();
                T* __restrict hi = brick_row_hi[by % 2].data();
                if (y == y0) {
                    std::copy(row_lo.begin(), row_lo.end(), lo);
                    std::copy(row_hi.begin(), row_hi.end(), hi);
                } else {
                    for (std::size_t x = 0; x < nx; ++x)
                        lo[x] = lower(lo[x], row_lo[x]), hi[x] = upper(hi[x], row_hi[x]);
                }
                if (y < y1) continue;
                ValueRange* ranges =
                    &out[(std::size_t(bz) * std::size_t(bricks.y) + std::size_t(by)) *
                         std::size_t(bricks.x)];
                for (int bx = 0; bx < bricks.x; ++bx) {
                    int x0, x1;
                    voxels(bx, 0, x0, x1);
                    T l = lo[x0], h = hi[x0];
                    for (int x = x0 + 1; x <= x1; ++x)
                        l = lower(l, lo[x]), h = upper(h, hi[x]);
                    ranges[bx] = (l != l || h != h) ? ValueRange{-kInf, kInf}
                                                    : ValueRange{float(l), float(h)};
                }
            }
        }
    }
}

// The ranges of the bricks in the slabs [bz_begin, bz_end): each brick's range is that of
// the cells it covers and one cell more on every side, for sample positions that
// rounding puts a hair outside it. It is taken separably: per row of cells the range of
// each brick's span along x, per plane their ranges over each brick's span along y, and
// those of the planes in each brick's span along z; every plane of cells is made once.
void brick_ranges(const Volume& volume, FilterTaps taps, float cubic_a, int B,
                  Vec3i bricks, int bz_begin, int bz_end, LargeArray<ValueRange>& out) {
    if (taps == FilterTaps::Corners) {
        visit_voxel_type(volume.type(), [&](auto tag) {
            corner_brick_ranges<decltype(tag)>(volume, B, bricks, bz_begin, bz_end, out);
        });
        return;
    }
    constexpr float kInf = std::numeric_limits<float>::infinity();
    CellRanges cell_ranges(volume, taps, cubic_a);
    const Vec3i cells = cell_ranges.cells();
    auto span = [B](int b, int n, int& lo, int& hi) { brick_span(b, B, n, lo, hi); };
    auto merge = [](ValueRange a, ValueRange b) {
        return ValueRange{std::min(a.min, b.min), std::max(a.max, b.max)};
    };
    const std::size_t per_slab = std::size_t(bricks.x) * std::size_t(bricks.y);
    std::fill(out.begin() + std::ptrdiff_t(per_slab) * bz_begin,
              out.begin() + std::ptrdiff_t(per_slab) * bz_end, ValueRange{kInf, -kInf});
    const std::size_t plane_cells = std::size_t(cells.x) * std::size_t(cells.y);
    std::vector<float> lo(plane_cells), hi(plane_cells);
    std::vector<ValueRange> along_x(std::size_t(cells.y) * std::size_t(bricks.x));
    std::vector<ValueRange> along_xy(per_slab);
    int first_plane, last_plane, unused;
    span(bz_begin, cells.z, first_plane, unused);
    span(bz_end - 1, cells.z, unused, last_plane);
    for (int z = first_plane; z <= last_plane; ++z) {
        cell_ranges.plane(z, lo.data(), hi.data());
        for (int y = 0; y < cells.y; ++y) {
            const float* row_lo = &lo[std::size_t(y) * cells.x];
            const float* row_hi = &hi[std::size_t(y) * cells.x];
            for (int bx = 0; bx < bricks.x; ++bx) {
                int x0, x1;
                span(bx, cells.x, x0, x1);
                ValueRange r{row_lo[x0], row_hi[x0]};
                for (int x = x0 + 1; x <= x1; ++x) r = merge(r, {row_lo[x], row_hi[x]});
                along_x[std::size_t(y) * bricks.x + bx] = r;
            }
        }
        for (int by = 0; by < bricks.y; ++by) {
            int y0, y1;
            span(by, cells.y, y0, y1);
            for (int bx = 0; bx < bricks.x; ++bx) {
                ValueRange r = along_x[std::size_t(y0) * bricks.x + bx];
                for (int y = y0 + 1; y <= y1; ++y)
                    r = merge(r, along_x[std::size_t(y) * bricks.x + bx]);
                along_xy[std::size_t(by) * bricks.x + bx] = r;
            }
        }
        // The slabs whose span holds plane z.
        for (int bz = std::max(bz_begin, (z - 1) / B - 1);
             bz < std::min(bz_end, (z + 1) / B + 1); ++bz) {
            int z0, z1;
            span(bz, cells.z, z0, z1);
            if (z < z0 || z > z1) continue;
            ValueRange* slab = &out[per_slab * std::size_t(bz)];
            for (std::size_t i = 0; i < per_slab; ++i)
                slab[i] = merge(slab[i], along_xy[i]);
        }
    }
}

// dilated_cells(): the 64 one-bit codes of a brick of 4^3 cells as one word, bit
// x + 4 y + 16 z; per axis the bits of the cells in the brick's first and last layer.
using BrickMask = std::uint64_t;
struct MaskAxis {
    int stride;  // the bit distance between neighbouring cells along the axis
    BrickMask first, last;
};
constexpr MaskAxis kMaskAxes[3] = {{1, 0x1111111111111111, 0x8888888888888888},
                                   {4, 0x000F000F000F000F, 0xF000F000F000F000},
                                   {16, 0x000000000000FFFF, 0xFFFF000000000000}};

// The masks dilated by one cell along an axis: each cell takes its neighbours' bits along
// it, the first and last layer of cells from the neighbouring bricks, `brick_stride`
// apart in the grid (`bricks` of them along the axis).
void dilate_along(const MaskAxis& axis, std::ptrdiff_t brick_stride, int bricks,
                  const std::vector<BrickMask>& in, std::vector<BrickMask>& out) {
    const int across = 3 * axis.stride;  // from the first layer to the last
    for (std::size_t b = 0; b < in.size(); ++b) {
        const int position = int(std::ptrdiff_t(b) / brick_stride % bricks);
        const BrickMask m = in[b];
        BrickMask grown =
            m | ((m << axis.stride) & ~axis.first) | ((m >> axis.stride) & ~axis.last);
        if (position > 0)
            grown |= (in[b - std::size_t(brick_stride)] & axis.last) >> across;
        if (position + 1 < bricks)
            grown |= (in[b + std::size_t(brick_stride)] & axis.first) << across;
        out[b] = grown;
    }
}

}  // namespace

LargeArray<std::uint32_t> dilated_cells(std::span<const std::uint32_t> cells,
                                        Vec3i bricks, int radius) {
    const std::size_t count =
        std::size_t(bricks.x) * std::size_t(bricks.y) * std::size_t(bricks.z);
    std::vector<BrickMask> masks(count), grown(count);
    for (std::size_t b = 0; b < count; ++b)
        masks[b] = BrickMask(cells[2 * b]) | BrickMask(cells[2 * b + 1]) << 32;
    // A box of cells is the product of its spans along the axes: radius passes of one
    // cell along each axis in turn.
    const std::ptrdiff_t brick_strides[3] = {1, bricks.x,
                                             std::ptrdiff_t(bricks.x) * bricks.y};
    const int extents[3] = {bricks.x, bricks.y, bricks.z};
    for (int a = 0; a < 3; ++a)
        for (int pass = 0; pass < radius; ++pass) {
            dilate_along(kMaskAxes[a], brick_strides[a], extents[a], masks, grown);
            masks.swap(grown);
        }
    LargeArray<std::uint32_t> out(2 * count);
    for (std::size_t b = 0; b < count; ++b) {
        out[2 * b] = std::uint32_t(masks[b]);
        out[2 * b + 1] = std::uint32_t(masks[b] >> 32);
    }
    return out;
}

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

MinMaxGrid::MinMaxGrid(const Volume& volume, FilterTaps taps, int brick_size,
                       float cubic_a)
    : brick_size_(brick_size), taps_(taps), cubic_a_(cubic_a) {
    const Vec3i cells = CellRanges::cells(volume.dims());
    for (int a = 0; a < 3; ++a) bricks_[a] = (cells[a] + brick_size - 1) / brick_size;
    ranges_.resize(std::size_t(brick_count()));
    parallel_ranges(bricks_.z, [&](int z0, int z1) {
        brick_ranges(volume, taps, cubic_a, brick_size, bricks_, z0, z1, ranges_);
    });
    margin_ = rounding_margin(volume.range());
    for (ValueRange& range : ranges_) range = widened(range, margin_);
}

MinMaxGrid MinMaxGrid::unbounded() {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    MinMaxGrid grid;
    grid.brick_size_ = 1 << 30;  // larger than any volume
    grid.bricks_ = {1, 1, 1};
    grid.ranges_ = {{-kInf, kInf}};
    return grid;
}

}  // namespace volvis
