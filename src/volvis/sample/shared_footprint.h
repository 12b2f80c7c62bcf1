// SharedFootprint: the voxels of a packet's tri-cubic footprints, read once for all of
// its lanes.
//
// Each lane of a tri-cubic packet sample reads 16 rows of four voxels. Loaded lane by
// lane, that is 256 loads per sample of sixteen lanes, each inserted into a vector through
// the shuffle unit, which by their count bound the filter. But a packet's samples at one
// step lie on a common plane (Tracer::Packet), their cells mostly within three of one
// another along each axis, so their footprints overlap: where the cells lie within four,
// all of them fit a block of 8 x 8 voxels by up to seven slices. SharedFootprint loads that block once, a row of eight voxels at a time,
// and picks each lane's four voxels of a row out of it with one permutation across the
// vector for all lanes (AVX-512 VBMI for 8-bit voxels, BW for 16-bit ones). The values are
// those that the lane-by-lane loads give, so the filter's results are the same to the bit.
//
// It spares the lane-by-lane loads where the lanes lie on a plane across the rays: see
// BM_SamplePacket<CubicFilter, ...> in bench/kernels_benchmark.cpp, whose packets it
// takes, and the tri-cubic cases of `volvis bench` for whole frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "volvis/util/force_inline.h"
#include "volvis/util/simd.h"
#include "volvis/util/vecmath.h"

#if defined(__AVX512BW__)
#include <immintrin.h>
#endif

namespace volvis {

#if defined(__AVX512BW__)

template <typename T>
class SharedFootprint {
  public:
    static constexpr bool kBytes = std::is_integral_v<T> && sizeof(T) == 1;
    static constexpr bool kWords = std::is_integral_v<T> && sizeof(T) == 2;
#if defined(__AVX512VBMI__)
    static constexpr bool kSupported = kBytes || kWords;
#else
    static constexpr bool kSupported = kWords;
#endif

    // Loads the block around the `wanted` lanes' cells (the cells of tri-cubic samples:
    // their taps lie at cell - 1 .. cell + 2), for the volume `data` of `dims` voxels
    // with the rows stride_y and the slices stride_z voxels apart. Returns false, having
    // loaded nothing, where some wanted lane is not `interior` (has a tap outside the
    // volume), where their cells lie more than four apart along x or y, or more than
    // kMaxDepth apart along z, or where the block would reach beyond the volume's last
    // voxel. The lanes that are not wanted read some voxels of the block.
    VOLVIS_FORCE_INLINE bool load(const T* data, Vec3i dims, std::ptrdiff_t stride_y,
                                  std::ptrdiff_t stride_z, simd::Int cx, simd::Int cy,
                                  simd::Int cz, simd::Mask wanted, simd::Mask interior) {
        using namespace simd;
        if (any(wanted & ~interior) || none(wanted)) return false;
        const Int far = splat(0x7fffffff);
        const int x = min_lane(select(wanted, cx, far)),
                  y = min_lane(select(wanted, cy, far)),
                  z = min_lane(select(wanted, cz, far));
        const Int dx = select(wanted, cx - x, splat(0)),
                  dy = select(wanted, cy - y, splat(0)),
                  dz = select(wanted, cz - z, splat(0));
        if (any((dx > kMaxSpread) | (dy > kMaxSpread) | (dz > kMaxDepth))) return false;
        deep_ = any(dz >= kSlicesPerTable);
        const int slices = deep_ ? kMostSlices : kMostSlices - kSlicesPerTable;
        // The block's first voxel is the lowest lane's first tap, inside the volume.
        const std::ptrdiff_t first =
            (x - 1) + (y - 1) * stride_y + std::ptrdiff_t(z - 1) * stride_z;
        const std::ptrdiff_t last =
            first + (slices - 1) * stride_z + (kRows - 1) * stride_y + (kRows - 1);
        if (last >= std::ptrdiff_t(dims.x) * dims.y * dims.z) return false;
        const T* block = data + first;
        for (int s = 0; s < kMostSlices; ++s)
            if (s < slices) load_slice(block + s * stride_z, stride_y, slice_[s]);
        // Lane i's first voxel in its table; a row of taps is four in a row from it.
        if constexpr (kBytes) {
            const Int at = ((dz & 1) << 6) | (dy << 3) | dx;
            index_ = at * 0x01010101 + 0x03020100;
            deep_lanes_ = _mm512_movepi8_mask(__m512i(dz >= kSlicesPerTable));
        } else {
            const Int at = (dy << 3) | dx;
            index_ = at * 0x00010001 + 0x00010000;
            deep_lanes_ = _mm512_movepi16_mask(__m512i(dz >= kSlicesPerTable));
        }
        return true;
    }

    // Lane i of row[c] holds the voxel at (cx - 1 + c, cy - 1 + j, cz - 1 + k) of lane i,
    // as a float, for the wanted lanes of load().
    VOLVIS_FORCE_INLINE void row(int j, int k, simd::Float row[4]) const {
        using namespace simd;
        if constexpr (kBytes) {
            const __m512i at = __m512i(index_ + j * 0x08080808);
            __m512i quads = pick(at, k);
            if (deep_)
                quads = _mm512_mask_blend_epi8(deep_lanes_, quads,
                                               pick(at, k + kSlicesPerTable));
            for (int c = 0; c < 4; ++c) row[c] = voxel_in_words<T>(Int(quads), c);
        } else {
            // Two words per lane in each: the first two voxels, then the last two.
            const Int at = index_ + j * 0x00080008;
            __m512i low = pick(__m512i(at), k), high = pick(__m512i(at + 0x00020002), k);
            if (deep_) {
                low = _mm512_mask_blend_epi16(deep_lanes_, low,
                                              pick(__m512i(at), k + kSlicesPerTable));
                high = _mm512_mask_blend_epi16(
                    deep_lanes_, high,
                    pick(__m512i(at + 0x00020002), k + kSlicesPerTable));
            }
            row[0] = voxel_in_words<T>(Int(low), 0);
            row[1] = voxel_in_words<T>(Int(low), 1);
            row[2] = voxel_in_words<T>(Int(high), 0);
            row[3] = voxel_in_words<T>(Int(high), 1);
        }
    }

  private:
    // The block's rows along x, of eight voxels, and its rows per slice.
    static constexpr int kRows = 8;
    // The most that the wanted lanes' cells may lie apart along x and y: a row of four
    // taps then lies within a row of the block.
    static constexpr int kMaxSpread = kRows - 4;
    // The slices that one permutation picks from (two 64-byte vectors): two of 8-bit
    // voxels, one of 16-bit ones, which fill both vectors.
    static constexpr int kSlicesPerTable = kBytes ? 2 : 1;
    // Lanes whose cells lie up to 2 kSlicesPerTable - 1 apart along z pick from two
    // tables; the block then has four slices of taps and those of the lanes behind.
    static constexpr int kMaxDepth = 2 * kSlicesPerTable - 1;
    static constexpr int kMostSlices = 4 + kMaxDepth;
    static constexpr int kVectorsPerSlice = kBytes ? 1 : 2;

    using LaneMask = std::conditional_t<kBytes, __mmask64, __mmask32>;

    // The kRows rows of kRows voxels from `row0` on, stride_y apart, into the slice's
    // vectors (row r at bytes r * 8 of 8-bit voxels, or words r * 8 of 16-bit ones,
    // across the two vectors).
    VOLVIS_FORCE_INLINE static void load_slice(const T* row0, std::ptrdiff_t stride_y,
                                               __m512i* out) {
        constexpr int kRowBytes = kRows * sizeof(T);
        auto rows = [&](int r) {  // rows r and r + 1 (8-bit), or row r (16-bit)
            const T* p = row0 + r * stride_y;
            if constexpr (kBytes) {
                std::int64_t a, b;
                std::memcpy(&a, p, kRowBytes);
                std::memcpy(&b, p + stride_y, kRowBytes);
                return _mm_insert_epi64(_mm_cvtsi64_si128(a), b, 1);
            } else {
                return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
            }
        };
        constexpr int kStep = kBytes ? 2 : 1;  // rows per 128 bits
        for (int v = 0; v < kVectorsPerSlice; ++v) {
            const int r = v * 4 * kStep;
            __m512i x = _mm512_castsi128_si512(rows(r));
            x = _mm512_inserti32x4(x, rows(r + kStep), 1);
            x = _mm512_inserti32x4(x, rows(r + 2 * kStep), 2);
            x = _mm512_inserti32x4(x, rows(r + 3 * kStep), 3);
            out[v] = x;
        }
    }

    // The elements at `at` (bytes or words) of the table whose first slice is `slice`.
    VOLVIS_FORCE_INLINE __m512i pick(__m512i at, int slice) const {
        if constexpr (kBytes)
            return _mm512_permutex2var_epi8(slice_[slice][0], at, slice_[slice + 1][0]);
        else
            return _mm512_permutex2var_epi16(slice_[slice][0], at, slice_[slice][1]);
    }

    __m512i slice_[kMostSlices][kVectorsPerSlice];
    simd::Int index_;
    LaneMask deep_lanes_;
    bool deep_ = false;
};

#else

// Without AVX-512 the lanes' footprints are read lane by lane.
template <typename T>
struct SharedFootprint {
    static constexpr bool kSupported = false;
};

#endif

}  // namespace volvis
