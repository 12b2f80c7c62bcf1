#include "volvis/render/cell_ranges.h"

#include <algorithm>
#include <array>
#include <limits>
#include <type_traits>
#include <vector>

namespace volvis {

class CellRanges::Planes {
  public:
    virtual ~Planes() = default;
    virtual Vec3i cells() const = 0;
    virtual void plane(int z, float* lo, float* hi) = 0;
    virtual void block(Vec3i first, float* lo, float* hi) const = 0;
};

namespace {

// The Bernstein coefficients are separable: those of a cell are its taps weighted axis by
// axis, and their range is the range over the coefficients along z of the ranges over
// those along x and y. So a plane of cells is made from kPhases + 1 planes of voxels
// weighted along z (the lower and upper corners' planes, and for the cubic the two inner
// coefficients' planes, from the four planes of voxels around), each reduced to the
// ranges of its coefficients along x and y per cell, row by row with the few rows of
// coefficients along x that a row of cells reads kept in L1. The upper corners' plane is
// kept for the next plane of cells, whose lower one it is. A block of cells is made from
// its own taps alone, axis by axis.
template <typename T, int kPhases>
class BernsteinPlanes final : public CellRanges::Planes {
  public:
    BernsteinPlanes(const Volume& volume, float cubic_a)
        : voxels_(volume.data<T>()),
          dims_(volume.dims()),
          cells_(CellRanges::cells(dims_)),
          q_(-cubic_a / 3.f),
          width_(cells_.x + 1),
          plane_size_(std::size_t(dims_.x) * std::size_t(dims_.y)),
          cell_plane_size_(std::size_t(cells_.x) * std::size_t(cells_.y)) {}

    Vec3i cells() const override { return cells_; }

    void plane(int z, float* lo, float* hi) override {
        // The planes' buffers are made on the first plane: blocks need none.
        if (weighted_.empty()) allocate_planes();
        // The upper corners' ranges of the last plane are the lower corners' of this one.
        if (upper_of_ == z - 1 && z > 0) {
            std::swap(lo_[0], lo_[kPhases]);
            std::swap(hi_[0], hi_[kPhases]);
        } else {
            xy_ranges(voxel_plane(z), lo_[0].data(), hi_[0].data());
        }
        xy_ranges(voxel_plane(z + 1), lo_[kPhases].data(), hi_[kPhases].data());
        upper_of_ = z;
        if constexpr (kPhases == 3) {
            const float q = q_;
            const float* a = voxel_plane(z - 1);
            const float* b = voxel_plane(z);
            const float* c = voxel_plane(z + 1);
            const float* d = voxel_plane(z + 2);
            for (std::size_t i = 0; i < plane_size_; ++i)
                weighted_[i] = first_inner(q, a[i], b[i], c[i]);
            xy_ranges(weighted_.data(), lo_[1].data(), hi_[1].data());
            for (std::size_t i = 0; i < plane_size_; ++i)
                weighted_[i] = second_inner(q, b[i], c[i], d[i]);
            xy_ranges(weighted_.data(), lo_[2].data(), hi_[2].data());
        }
        for (std::size_t i = 0; i < cell_plane_size_; ++i) {
            float l = lower(lo_[0][i], lo_[kPhases][i]),
                  h = upper(hi_[0][i], hi_[kPhases][i]);
            for (int p = 1; p < kPhases; ++p)
                l = lower(l, lo_[p][i]), h = upper(h, hi_[p][i]);
            lo[i] = l, hi[i] = h;
        }
        if constexpr (kNaNs) {
            constexpr float kInf = std::numeric_limits<float>::infinity();
            for (std::size_t i = 0; i < cell_plane_size_; ++i)
                if (lo[i] != lo[i] || hi[i] != hi[i]) lo[i] = -kInf, hi[i] = kInf;
        }
    }

    void block(Vec3i first, float* lo, float* hi) const override {
        constexpr int B = CellRanges::kBlock;
        Taps tap;
        for (int axis = 0; axis < 3; ++axis)
            for (int t = 0; t < kTaps; ++t)
                tap[axis][t] = std::clamp(first[axis] - kBefore + t, 0, dims_[axis] - 1);
        if constexpr (kPhases == 3)
            cubic_block(tap, lo, hi);
        else
            corner_block(tap, lo, hi);
        constexpr int kCells = B * B * B;
        if constexpr (kNaNs) {
            constexpr float kInf = std::numeric_limits<float>::infinity();
            for (int i = 0; i < kCells; ++i)
                if (lo[i] != lo[i] || hi[i] != hi[i]) lo[i] = -kInf, hi[i] = kInf;
        }
        // Cells beyond the volume's last take the last's range.
        const Vec3i last = cells_ - Vec3i(1, 1, 1) - first;
        if (last.x < B - 1 || last.y < B - 1 || last.z < B - 1)
            for (int k = 0; k < B; ++k)
                for (int j = 0; j < B; ++j)
                    for (int i = 0; i < B; ++i) {
                        const int from =
                            std::min(i, last.x) +
                            B * (std::min(j, last.y) + B * std::min(k, last.z));
                        lo[i + B * (j + B * k)] = lo[from];
                        hi[i + B * (j + B * k)] = hi[from];
                    }
    }

  private:
    static constexpr int kTaps = CellRanges::kBlock + kPhases;  // per axis, of a block
    static constexpr int kBefore = kPhases == 3 ? 1 : 0;  // taps before a cell's corner
    // A row of taps as floats, padded to 8: whole rows of eight make the tri-linear
    // blocks' loops faster (the tri-linear cases of BM_Edit).
    static constexpr int kRowOfTaps = 8;
    static_assert(kTaps <= kRowOfTaps);
    // Per axis the voxels a block's taps are, clamped into the volume.
    using Taps = std::array<std::array<int, kTaps>, 3>;

    // The taps of row (y, z), as floats, into r.
    void read_taps(const Taps& tap, int y, int z, float* r) const {
        const T* row = voxels_ + std::size_t(tap[2][z]) * plane_size_ +
                       std::size_t(tap[1][y]) * std::size_t(dims_.x);
        for (int t = 0; t < kTaps; ++t) r[t] = float(row[tap[0][t]]);
    }

    // A tri-linear block: the ranges of its voxels over two neighbours along x, then y,
    // then z.
    void corner_block(const Taps& tap, float* lo, float* hi) const {
        constexpr int B = CellRanges::kBlock;
        float voxels[kTaps][kTaps][kRowOfTaps];
        for (int z = 0; z < kTaps; ++z)
            for (int y = 0; y < kTaps; ++y) read_taps(tap, y, z, voxels[z][y]);
        float lo_x[kTaps][kTaps][B], hi_x[kTaps][kTaps][B];
        for (int z = 0; z < kTaps; ++z)
            for (int y = 0; y < kTaps; ++y)
                for (int i = 0; i < B; ++i) {
                    lo_x[z][y][i] = lower(voxels[z][y][i], voxels[z][y][i + 1]);
                    hi_x[z][y][i] = upper(voxels[z][y][i], voxels[z][y][i + 1]);
                }
        float lo_y[kTaps][B][B], hi_y[kTaps][B][B];
        for (int z = 0; z < kTaps; ++z)
            for (int j = 0; j < B; ++j)
                for (int i = 0; i < B; ++i) {
                    lo_y[z][j][i] = lower(lo_x[z][j][i], lo_x[z][j + 1][i]);
                    hi_y[z][j][i] = upper(hi_x[z][j][i], hi_x[z][j + 1][i]);
                }
        for (int k = 0; k < B; ++k)
            for (int j = 0; j < B; ++j)
                for (int i = 0; i < B; ++i) {
                    lo[i + B * (j + B * k)] = lower(lo_y[k][j][i], lo_y[k + 1][j][i]);
                    hi[i + B * (j + B * k)] = upper(hi_y[k][j][i], hi_y[k + 1][j][i]);
                }
    }

    // A tri-cubic block, axis by axis: the coefficients along x per row of taps, then
    // the inner coefficients along z per column of those (the outer ones are the
    // corners' rows), then those along y, each cell's reduced with the others' as they
    // are made. Each step keeps the four cells' coefficients of its axis next to one
    // another, so that the last two run over vectors of 16 values.
    void cubic_block(const Taps& tap, float* lo, float* hi) const {
        constexpr int B = CellRanges::kBlock;
        constexpr int kRow = 4 * B;  // coefficient c of cell i at c * B + i
        const float q = q_;
        // Along x, per row of taps.
        float along_x[kTaps][kTaps][kRow];
        for (int z = 0; z < kTaps; ++z)
            for (int y = 0; y < kTaps; ++y) {
                float r[kRowOfTaps];
                read_taps(tap, y, z, r);
                float* out = along_x[z][y];
                for (int i = 0; i < B; ++i) {
                    out[i] = r[i + 1];
                    out[B + i] = first_inner(q, r[i], r[i + 1], r[i + 2]);
                    out[2 * B + i] = second_inner(q, r[i + 1], r[i + 2], r[i + 3]);
                    out[3 * B + i] = r[i + 2];
                }
            }
        // The inner coefficients along z, per column of those.
        float inner_z[B][2][kTaps][kRow];
        for (int k = 0; k < B; ++k)
            for (int y = 0; y < kTaps; ++y)
                for (int e = 0; e < kRow; ++e) {
                    const float a = along_x[k][y][e], b = along_x[k + 1][y][e],
                                c = along_x[k + 2][y][e], d = along_x[k + 3][y][e];
                    inner_z[k][0][y][e] = first_inner(q, a, b, c);
                    inner_z[k][1][y][e] = second_inner(q, b, c, d);
                }
        // Along y, reduced with the rest.
        for (int k = 0; k < B; ++k) {
            const float(*planes[4])[kRow] = {along_x[k + 1], inner_z[k][0], inner_z[k][1],
                                             along_x[k + 2]};
            for (int j = 0; j < B; ++j) {
                float l[kRow], h[kRow];
                for (int c = 0; c < 4; ++c) {
                    const float(*__restrict rows)[kRow] = planes[c] + j;
                    for (int e = 0; e < kRow; ++e) {
                        const float inner0 =
                            first_inner(q, rows[0][e], rows[1][e], rows[2][e]);
                        const float inner1 =
                            second_inner(q, rows[1][e], rows[2][e], rows[3][e]);
                        const float lo_y =
                            lower(lower(rows[1][e], rows[2][e]), lower(inner0, inner1));
                        const float hi_y =
                            upper(upper(rows[1][e], rows[2][e]), upper(inner0, inner1));
                        if (c == 0)
                            l[e] = lo_y, h[e] = hi_y;
                        else
                            l[e] = lower(l[e], lo_y), h[e] = upper(h[e], hi_y);
                    }
                }
                float cells_lo[B], cells_hi[B];
                for (int i = 0; i < B; ++i)
                    cells_lo[i] =
                        lower(lower(l[i], l[B + i]), lower(l[2 * B + i], l[3 * B + i])),
                    cells_hi[i] =
                        upper(upper(h[i], h[B + i]), upper(h[2 * B + i], h[3 * B + i]));
                std::copy_n(cells_lo, B, lo + B * (j + B * k));
                std::copy_n(cells_hi, B, hi + B * (j + B * k));
            }
        }
    }

    void allocate_planes() {
        for (VoxelPlane& p : voxel_planes_) p.values.resize(plane_size_);
        weighted_.resize(plane_size_);
        for (int i = 0; i < kPhases + 1; ++i) {
            lo_[i].resize(cell_plane_size_);
            hi_[i].resize(cell_plane_size_);
        }
        row_.resize(std::size_t(width_) + 3);
        for (auto& r : along_x_) r.values.resize(kPhases * std::size_t(width_));
        y_lo_.resize(kPhases * std::size_t(width_));
        y_hi_.resize(y_lo_.size());
    }

    // Only floating-point voxels can be NaN; their minima and maxima keep a NaN.
    static constexpr bool kNaNs = std::is_floating_point_v<T>;
    static float lower(float a, float b) {
        if constexpr (kNaNs) return (b < a || b != b) ? b : a;
        return std::min(a, b);
    }
    static float upper(float a, float b) {
        if constexpr (kNaNs) return (b > a || b != b) ? b : a;
        return std::max(a, b);
    }

    // The inner Bernstein coefficients of the cubic on a cell with the samples s0 (its
    // lower corner) and s1 (its upper one), sm before and s2 after them.
    // q = -a / 3, passed in so that the loops hold it in a register.
    static float first_inner(float q, float sm, float s0, float s1) {
        return s0 + q * (s1 - sm);
    }
    static float second_inner(float q, float s0, float s1, float s2) {
        return s1 - q * (s2 - s0);
    }

    // Voxel plane z, clamped into the volume, as floats. Four consecutive planes, which
    // one plane of cells reads, fall in different slots.
    const float* voxel_plane(int z) {
        z = std::clamp(z, 0, dims_.z - 1);
        VoxelPlane& slot = voxel_planes_[std::size_t(z & 3)];
        if (slot.z != z) {
            slot.z = z;
            const T* v = voxels_ + std::size_t(z) * plane_size_;
            for (std::size_t i = 0; i < plane_size_; ++i) slot.values[i] = float(v[i]);
        }
        return slot.values.data();
    }

    // The coefficients along x of row y (clamped) of `plane`: kPhases arrays of width_,
    // the last element of each holding the upper corner of the last cell. Four
    // consecutive rows, which one row of cells reads, fall in different slots.
    const float* along_x(const float* plane, int y) {
        y = std::clamp(y, 0, dims_.y - 1);
        Row& slot = along_x_[std::size_t(y & 3)];
        if (slot.plane == plane && slot.y == y) return slot.values.data();
        slot.plane = plane, slot.y = y;
        const float* voxels = plane + std::size_t(y) * dims_.x;
        // Padded as the filters clamp: r[-1] .. r[width_ + 1].
        std::copy_n(voxels, dims_.x, row_.data() + 1);
        row_[0] = voxels[0];
        for (int i = dims_.x; i <= width_ + 1; ++i)
            row_[std::size_t(i + 1)] = voxels[dims_.x - 1];
        const float q = q_;
        const float* __restrict r = row_.data() + 1;
        float* __restrict out = slot.values.data();
        for (int x = 0; x < width_; ++x) out[x] = r[x];
        if constexpr (kPhases == 3)
            for (int x = 0; x < width_; ++x) {
                out[width_ + x] = first_inner(q, r[x - 1], r[x], r[x + 1]);
                out[2 * width_ + x] = second_inner(q, r[x], r[x + 1], r[x + 2]);
            }
        return out;
    }

    // Per cell, the range of the coefficients along x and y of a plane of voxels (or of
    // their weighted sums along z).
    void xy_ranges(const float* plane, float* lo, float* hi) {
        const float q = q_;
        for (auto& r : along_x_) r.plane = nullptr;
        for (int cy = 0; cy < cells_.y; ++cy) {
            const float* __restrict r0 = along_x(plane, cy);
            const float* __restrict r1 = along_x(plane, cy + 1);
            // Per phase along x, the range over the coefficients along y. (The
            // pointers do not alias, which the compiler needs to know to vectorise.)
            float* __restrict y_lo = y_lo_.data();
            float* __restrict y_hi = y_hi_.data();
            if constexpr (kPhases == 3) {
                const float* __restrict rm = along_x(plane, cy - 1);
                const float* __restrict r2 = along_x(plane, cy + 2);
                for (int x = 0; x < kPhases * width_; ++x) {
                    const float inner0 = first_inner(q, rm[x], r0[x], r1[x]);
                    const float inner1 = second_inner(q, r0[x], r1[x], r2[x]);
                    y_lo[x] = lower(lower(r0[x], r1[x]), lower(inner0, inner1));
                    y_hi[x] = upper(upper(r0[x], r1[x]), upper(inner0, inner1));
                }
            } else {
                for (int x = 0; x < kPhases * width_; ++x)
                    y_lo[x] = lower(r0[x], r1[x]), y_hi[x] = upper(r0[x], r1[x]);
            }
            // Then over those along x.
            float* __restrict out_lo = lo + std::size_t(cy) * cells_.x;
            float* __restrict out_hi = hi + std::size_t(cy) * cells_.x;
            const float* __restrict l = y_lo_.data();
            const float* __restrict h = y_hi_.data();
            for (int x = 0; x < cells_.x; ++x)
                out_lo[x] = lower(l[x], l[x + 1]), out_hi[x] = upper(h[x], h[x + 1]);
            for (int px = 1; px < kPhases; ++px)
                for (int x = 0; x < cells_.x; ++x)
                    out_lo[x] = lower(out_lo[x], l[px * width_ + x]),
                    out_hi[x] = upper(out_hi[x], h[px * width_ + x]);
        }
    }

    struct VoxelPlane {
        int z = -1;
        std::vector<float> values;
    };
    struct Row {
        const float* plane = nullptr;
        int y = -1;
        std::vector<float> values;
    };

    const T* voxels_;
    Vec3i dims_, cells_;
    float q_;  // -a / 3
    int width_;
    std::size_t plane_size_, cell_plane_size_;
    std::array<VoxelPlane, 4> voxel_planes_;
    std::vector<float> weighted_;  // a plane of voxels weighted along z
    // Per phase along z, the ranges over x and y of the plane of cells; upper_of_ is the
    // plane of cells whose upper corners' ranges lo_[kPhases], hi_[kPhases] hold.
    std::array<std::vector<float>, kPhases + 1> lo_, hi_;
    int upper_of_ = -2;
    std::vector<float> row_;
    std::array<Row, 4> along_x_;
    std::vector<float> y_lo_, y_hi_;
};

}  // namespace

CellRanges::CellRanges(const Volume& volume, FilterTaps taps, float cubic_a) {
    visit_voxel_type(volume.type(), [&](auto tag) {
        using T = decltype(tag);
        if (taps == FilterTaps::Cubic)
            planes_ = std::make_unique<BernsteinPlanes<T, 3>>(volume, cubic_a);
        else
            planes_ = std::make_unique<BernsteinPlanes<T, 1>>(volume, cubic_a);
    });
}

CellRanges::~CellRanges() = default;

Vec3i CellRanges::cells(Vec3i dims) {
    return {std::max(dims.x - 1, 1), std::max(dims.y - 1, 1), std::max(dims.z - 1, 1)};
}

Vec3i CellRanges::cells() const { return planes_->cells(); }

void CellRanges::plane(int z, float* lo, float* hi) { planes_->plane(z, lo, hi); }

void CellRanges::block(Vec3i first, float* lo, float* hi) const {
    planes_->block(first, lo, hi);
}

}  // namespace volvis
