// Vectors for tracing packets of rays in lock-step, in the compilers' generic vector
// extensions (GCC and Clang), as wide as one of the CPU's registers: sixteen lanes with
// AVX-512, eight with AVX, four otherwise. A vector wider than the registers would live
// in memory (GCC has no register for it and keeps it on the stack between operations),
// so every operation on it would be a round trip through memory.
//
// Voxels are loaded one by one from scalar addresses (load_lanes) rather than with a
// hardware gather: on the CPUs VolVis is tuned for a 16-lane gather retires about one
// element per cycle, slower than inserting scalar loads. Small tables that the lanes
// wait on are gathered (gather_lanes).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <type_traits>
#include <utility>

#include "volvis/util/force_inline.h"

#if defined(__SSE4_1__) || defined(__AVX__)
#include <immintrin.h>
#endif

namespace volvis::simd {

#if defined(__AVX512F__)
constexpr int kLanes = 16;
#elif defined(__AVX__)
constexpr int kLanes = 8;
#else
constexpr int kLanes = 4;
#endif

typedef float Float __attribute__((vector_size(kLanes * sizeof(float))));
typedef std::int32_t Int __attribute__((vector_size(kLanes * sizeof(std::int32_t))));
// A comparison's result: all bits set in the lanes where it holds.
using Mask = Int;

inline Float splat(float v) { return Float{} + v; }
inline Int splat(std::int32_t v) { return Int{} + v; }
// 0, 1, ..., kLanes - 1.
inline Int lane_index() {
    return []<int... I>(std::integer_sequence<int, I...>) { return Int{I...}; }
    (std::make_integer_sequence<int, kLanes>{});
}

inline Float min(Float a, Float b) { return a < b ? a : b; }
inline Float max(Float a, Float b) { return a > b ? a : b; }
inline Int min(Int a, Int b) { return a < b ? a : b; }
inline Int max(Int a, Int b) { return a > b ? a : b; }
inline Float select(Mask m, Float a, Float b) { return m ? a : b; }
inline Int select(Mask m, Int a, Int b) { return m ? a : b; }

// 64-bit voxel offsets, for volumes whose last voxels lie 2^31 or more beyond the first;
// the loads below take either kind (Offsets), as the filters' Offsets parameter says.
typedef std::int64_t Long __attribute__((vector_size(kLanes * sizeof(std::int64_t))));
inline Long widen(Int v) { return __builtin_convertvector(v, Long); }
inline Long select(Mask m, Long a, Long b) { return widen(m) ? a : b; }
template <typename Offsets>
concept LaneOffsets = std::is_same_v<Offsets, Int> || std::is_same_v<Offsets, Long>;
// The scalar type of one lane's offset.
template <LaneOffsets Offsets>
using LaneOffset =
    std::conditional_t<std::is_same_v<Offsets, Long>, std::int64_t, std::int32_t>;

// Scalar twins of the lane-wise functions, for code written once for float and Float.
inline float min(float a, float b) { return a < b ? a : b; }
inline float max(float a, float b) { return a > b ? a : b; }
inline float select(bool m, float a, float b) { return m ? a : b; }
inline bool select(bool m, bool a, bool b) { return m ? a : b; }
inline float abs(float v) { return std::abs(v); }
inline float sqrt(float v) { return std::sqrt(v); }
inline float pow(float base, float exponent) { return std::pow(base, exponent); }

// kLanes 3D vectors, one per lane.
struct Vec3 {
    Float x, y, z;
};
inline Float dot(const Vec3& a, const Vec3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

inline Float abs(Float v) { return select(v < 0.f, -v, v); }
inline Float sqrt(Float v) {
#if defined(__AVX512F__)
    // One instruction for all lanes (256-bit halves would go through memory), in the
    // zero-masking form with every lane set: GCC 12 warns of the plain form's undefined
    // source register (-Wmaybe-uninitialized).
    return Float(_mm512_maskz_sqrt_ps(__mmask16(0xffff), __m512(v)));
#elif defined(__AVX__)
    __m256 part[sizeof v / sizeof(__m256)];
    std::memcpy(part, &v, sizeof v);
    for (__m256& x : part) x = _mm256_sqrt_ps(x);
    std::memcpy(&v, part, sizeof v);
#else
    for (int i = 0; i < kLanes; ++i) v[i] = std::sqrt(v[i]);
#endif
    return v;
}
// base^exponent for base >= 0: by repeated squaring where the exponent is a whole number
// (as Phong exponents are), which differs from std::pow by rounding only, else lane by
// lane.
inline Float pow(Float base, float exponent) {
    if (exponent >= 0.f && exponent <= 4096.f && exponent == std::floor(exponent)) {
        Float result = Float{} + 1.f;
        for (unsigned e = unsigned(exponent); e != 0; e >>= 1) {
            if (e & 1u) result *= base;
            base *= base;
        }
        return result;
    }
    for (int i = 0; i < kLanes; ++i) base[i] = std::pow(base[i], exponent);
    return base;
}

// Conversions, truncating toward zero like the scalar casts.
inline Int to_int(Float v) { return __builtin_convertvector(v, Int); }
inline Float to_float(Int v) { return __builtin_convertvector(v, Float); }
// std::ceil lane by lane, for |v| < 2^31.
inline Float ceil(Float v) {
    Float truncated = to_float(to_int(v));
    return select(truncated < v, truncated + 1.f, truncated);
}
inline float ceil(float v) { return std::ceil(v); }

// The lanes of a and b, numbered 0 to 2 kLanes - 1, picked by the indices I.
template <int... I, typename V>
inline V shuffle(V a, V b) {
    static_assert(sizeof...(I) == kLanes);
#if defined(__clang__)
    return __builtin_shufflevector(a, b, I...);
#else
    return __builtin_shuffle(a, b, Int{I...});
#endif
}
// Lane i of the result holds lane Index(i) of a and b, numbered as in shuffle().
template <int (*Index)(int), typename V>
inline V shuffle_by(V a, V b) {
    return [&]<int... I>(std::integer_sequence<int, I...>) {
        return shuffle<Index(I)...>(a, b);
    }
    (std::make_integer_sequence<int, kLanes>{});
}

// Reductions across lanes, in the hot loop of every packet.
// The lanes set in m as the bits of an integer, lane i as bit i.
inline unsigned bits(Mask m) {
#if defined(__AVX512F__)
    __m512i v = __m512i(m);
    return _mm512_test_epi32_mask(v, v);
#elif defined(__AVX__)
    return unsigned(_mm256_movemask_ps(__m256(m)));
#else
    unsigned b = 0;
    for (int i = 0; i < kLanes; ++i) b |= unsigned(m[i] != 0) << i;
    return b;
#endif
}
inline bool any(Mask m) { return bits(m) != 0; }
template <int D>
constexpr int xor_lane(int i) {
    return i ^ D;
}
// Lane i of the result holds lane i ^ D of v.
template <int D, typename V>
inline V swap_lanes(V v) {
    return shuffle_by<xor_lane<D>>(v, v);
}
template <typename V>
inline auto min_lane(V v) {
    if constexpr (kLanes > 8) v = min(v, swap_lanes<8>(v));
    if constexpr (kLanes > 4) v = min(v, swap_lanes<4>(v));
    v = min(v, swap_lanes<2>(v));
    v = min(v, swap_lanes<1>(v));
    return v[0];
}
inline bool none(Mask m) { return !any(m); }
inline bool all(Mask m) { return bits(m) == (1u << kLanes) - 1; }

// Moving lanes: for work queued from some lanes of several packets or samples.
// The mask with lane i set where bit i of b is.
inline Mask mask_of(unsigned b) {
    return ((splat(std::int32_t(b)) >> lane_index()) & 1) != 0;
}
// Lane i holds lane index[i] of v (0 <= index[i] < kLanes).
template <typename V>
inline V permute(V v, Int index) {
#if defined(__AVX512F__)
    if constexpr (std::is_same_v<V, Float>)
        return Float(_mm512_maskz_permutexvar_ps(0xffff, __m512i(index), __m512(v)));
    else
        return Int(_mm512_maskz_permutexvar_epi32(0xffff, __m512i(index), __m512i(v)));
#elif defined(__AVX2__)
    if constexpr (std::is_same_v<V, Float>)
        return Float(_mm256_permutevar8x32_ps(__m256(v), __m256i(index)));
    else
        return Int(_mm256_permutevar8x32_epi32(__m256i(v), __m256i(index)));
#else
    V out;
    for (int i = 0; i < kLanes; ++i) out[i] = v[index[i]];
    return out;
#endif
}
// Lane i holds lane i + s of v, 0 beyond the last (0 <= s < kLanes).
template <typename V>
inline V shift_down(V v, int s) {
    const Int from = lane_index() + s;
    return select(from < kLanes, permute(v, min(from, splat(kLanes - 1))), V{});
}
#if !defined(__AVX512F__)
// Lane permutations for compress() and expand() without AVX-512's instructions, for
// each mask of kLanes (at most eight) lanes, lane i in bits 4i to 4i + 3: the lanes set
// in the mask in their order (compress), and each set lane's rank among them (expand).
namespace lane_tables {
constexpr std::array<std::uint32_t, 1u << kLanes> make(bool ranks) {
    static_assert(kLanes <= 8);
    std::array<std::uint32_t, 1u << kLanes> table{};
    for (unsigned m = 0; m < table.size(); ++m)
        for (unsigned i = 0, n = 0; i < unsigned(kLanes); ++i)
            if (m >> i & 1u) table[m] |= (ranks ? n : i) << 4 * (ranks ? i : n), ++n;
    return table;
}
inline constexpr auto kSetLanes = make(false), kRanks = make(true);
// The permutation index of each lane, out of its four bits of w.
inline Int lanes(std::uint32_t w) {
    return (splat(std::int32_t(w)) >> (lane_index() * 4)) & 15;
}
}  // namespace lane_tables
#endif

// The inverse of compress(): the first count(m) lanes of v, in their order, in the lanes
// set in m; the others 0.
inline Float expand(Mask m, Float v) {
#if defined(__AVX512F__)
    return Float(_mm512_maskz_expand_ps(__mmask16(bits(m)), __m512(v)));
#else
    return select(m, permute(v, lane_tables::lanes(lane_tables::kRanks[bits(m)])),
                  splat(0.f));
#endif
}
// The number of lanes set in m.
inline int count(Mask m) { return __builtin_popcount(bits(m)); }
// The lanes of v where m is set, in their order, as the first lanes of the result (the
// others 0).
inline Int compress(Mask m, Int v) {
#if defined(__AVX512F__)
    return Int(_mm512_maskz_compress_epi32(__mmask16(bits(m)), __m512i(v)));
#else
    const unsigned b = bits(m);
    return select(lane_index() < __builtin_popcount(b),
                  permute(v, lane_tables::lanes(lane_tables::kSetLanes[b])), splat(0));
#endif
}

// Lane i holds float(base[offset[i]]).
// The lanes go through memory: the offsets are stored once and the values gathered
// into an array read back as one vector, which compiles to plain scalar loads where
// inserting lane by lane would not.
template <typename T, LaneOffsets Offsets>
inline Float load_lanes(const T* base, Offsets offset) {
    alignas(sizeof(Offsets)) LaneOffset<Offsets> at[kLanes];
    std::memcpy(at, &offset, sizeof at);
    if constexpr (std::is_integral_v<T> && sizeof(T) < sizeof(std::int32_t)) {
        alignas(sizeof(Int)) std::int32_t values[kLanes];
        for (int i = 0; i < kLanes; ++i) values[i] = base[at[i]];
        Int v;
        std::memcpy(&v, values, sizeof v);
        return to_float(v);
    } else {
        alignas(sizeof(Float)) float values[kLanes];
        for (int i = 0; i < kLanes; ++i) values[i] = float(base[at[i]]);
        Float v;
        std::memcpy(&v, values, sizeof v);
        return v;
    }
}

// Voxel `index` of the 32-bit words v, each holding 32 / (8 sizeof(T)) voxels of type T
// little-endian (voxel 0 in the low bits), zero- or sign-extended as T is.
template <typename T>
inline Float voxel_in_words(Int v, int index) {
    constexpr int kBits = 8 * sizeof(T);
    static_assert(std::is_integral_v<T> && kBits < 32);
    if constexpr (std::is_signed_v<T>)
        return to_float((v << (32 - kBits * (index + 1))) >> (32 - kBits));
    else
        return to_float((v >> (kBits * index)) & ((1 << kBits) - 1));
}

// Lane i holds float(table[index[i]]), for small tables of floats or 8-bit integers that
// stay in the caches (the bricks' classification), read where the lanes wait on them.
// Under AVX-512 one hardware gather, whose result comes sooner there than kLanes loads
// inserted one by one; load_lanes() remains the faster for voxels, whose loads overlap
// with the filters' arithmetic. 8-bit entries come from the aligned 32-bit words that
// hold them, which share their cache lines and pages.
template <typename T>
inline Float gather_lanes(const T* table, Int index) {
#if defined(__AVX512F__)
    // The merging forms with every lane set: GCC 12 warns of the plain forms' undefined
    // source register (-Wmaybe-uninitialized).
    constexpr __mmask16 kAll = 0xffff;
    if constexpr (std::is_same_v<T, float>) {
        return Float(_mm512_mask_i32gather_ps(_mm512_setzero_ps(), kAll, __m512i(index),
                                              table, 4));
    } else {
        static_assert(std::is_integral_v<T> && sizeof(T) == 1);
        const auto address = reinterpret_cast<std::uintptr_t>(table);
        const auto* words =
            reinterpret_cast<const std::int32_t*>(address & ~std::uintptr_t(3));
        const Int byte = index + std::int32_t(address & 3);
        const Int word = Int(_mm512_mask_i32gather_epi32(_mm512_setzero_si512(), kAll,
                                                         __m512i(byte >> 2), words, 4));
        return voxel_in_words<T>(word >> ((byte & 3) << 3), 0);
    }
#else
    return load_lanes(table, index);
#endif
}

#if defined(__AVX__)
// kLanes / 4 vectors of 128 bits as one, q[0] in the lowest lanes. The vector width is
// picked by the preprocessor: clang checks both branches of an if constexpr on kLanes,
// which does not depend on a template's parameters.
inline Int joined_quarters(const __m128i* q) {
#if defined(__AVX512F__)
    __m512i w = _mm512_castsi128_si512(q[0]);
    w = _mm512_inserti32x4(w, q[1], 1);
    w = _mm512_inserti32x4(w, q[2], 2);
    w = _mm512_inserti32x4(w, q[3], 3);
    return Int(w);
#else
    return Int(_mm256_set_m128i(q[1], q[0]));
#endif
}
#endif

// Lane i of out[] holds the Word (16, 32 or 64 bits) at base + at[i], zero-extended to
// 32 bits for 16-bit words; 64-bit words fill out[0] (the first half of the lanes) and
// out[1] (the second), two 32-bit halves per lane. With AVX, 16- and 32-bit loads are
// inserted into the vectors in registers: a vector read back from scalar stores waits for
// them to retire (the stores cannot be forwarded to it), which would slow the packet
// filters down (BM_SamplePacket in bench/kernels_benchmark.cpp).
template <typename Word, typename T, typename Index>
VOLVIS_FORCE_INLINE inline void load_lane_words(const T* base, const Index at[kLanes],
                                                Int out[]) {
    static_assert(sizeof(Word) == 2 || sizeof(Word) == 4 || sizeof(Word) == 8);
    auto word = [&](int i) {
        Word w;
        std::memcpy(&w, base + at[i], sizeof w);
        return w;
    };
#if defined(__AVX__)
    if constexpr (sizeof(Word) <= 4) {
        constexpr int kPerQuarter = 16 / sizeof(Word);  // words in 128 bits
        __m128i quarters[sizeof(Word) * kLanes / 16];
        for (int q = 0; q < int(std::size(quarters)); ++q) {
            const int i = q * kPerQuarter;
            __m128i x;
            if constexpr (sizeof(Word) == 2) {
                x = _mm_cvtsi32_si128(word(i));
                x = _mm_insert_epi16(x, word(i + 1), 1);
                x = _mm_insert_epi16(x, word(i + 2), 2);
                x = _mm_insert_epi16(x, word(i + 3), 3);
                x = _mm_insert_epi16(x, word(i + 4), 4);
                x = _mm_insert_epi16(x, word(i + 5), 5);
                x = _mm_insert_epi16(x, word(i + 6), 6);
                x = _mm_insert_epi16(x, word(i + 7), 7);
            } else {
                x = _mm_cvtsi32_si128(std::int32_t(word(i)));
                x = _mm_insert_epi32(x, std::int32_t(word(i + 1)), 1);
                x = _mm_insert_epi32(x, std::int32_t(word(i + 2)), 2);
                x = _mm_insert_epi32(x, std::int32_t(word(i + 3)), 3);
            }
            quarters[q] = x;
        }
        if constexpr (sizeof(Word) == 2) {
            typedef std::uint16_t Words __attribute__((vector_size(kLanes * 2)));
            if constexpr (kLanes == 16)
                out[0] = __builtin_convertvector(
                    Words(_mm256_set_m128i(quarters[1], quarters[0])), Int);
            else
                out[0] = __builtin_convertvector(Words(quarters[0]), Int);
        } else {
            out[0] = joined_quarters(quarters);
        }
        return;
    }
#endif
    // Through memory: without AVX, and for 64-bit words, for which inserting them is the
    // slower way for the tri-cubic filter's quads (BM_SamplePacket<CubicFilter,
    // std::uint16_t>; insert_lane_qwords() for VoxelPairs).
    using Stored = std::conditional_t<sizeof(Word) == 2, std::int32_t, Word>;
    alignas(sizeof(Int)) Stored words[kLanes];
    for (int i = 0; i < kLanes; ++i) words[i] = Stored(word(i));
    std::memcpy(out, words, sizeof words);
}

// load_lane_words<std::uint64_t>() with the words inserted into the vectors in registers
// under AVX. For the 64-bit VoxelPairs of 16-bit voxels the CT head's MIP frames ran
// 0.99-1.10x as fast as without pairs this way, 0.81-1.02x through memory.
template <typename T, typename Index>
VOLVIS_FORCE_INLINE inline void insert_lane_qwords(const T* base, const Index at[kLanes],
                                                   Int out[2]) {
#if defined(__AVX__)
    auto word = [&](int i) {
        std::int64_t w;
        std::memcpy(&w, base + at[i], sizeof w);
        return w;
    };
    // Two words per 128 bits, kLanes / 4 of those per half of the lanes.
    constexpr int kPerHalf = kLanes / 4;
    __m128i quarters[2 * kPerHalf];
    for (int q = 0; q < 2 * kPerHalf; ++q)
        quarters[q] =
            _mm_insert_epi64(_mm_cvtsi64_si128(word(2 * q)), word(2 * q + 1), 1);
    for (int h = 0; h < 2; ++h) out[h] = joined_quarters(quarters + h * kPerHalf);
#else
    load_lane_words<std::uint64_t>(base, at, out);
#endif
}

// Lane i of `first` and `second` holds float(base[offset[i]]) and float(base[offset[i] +
// 1]): for 8- and 16-bit voxels both come from one load per lane, split in the vector.
template <typename T, LaneOffsets Offsets>
inline void load_lane_pairs(const T* base, Offsets offset, Float& first, Float& second) {
    if constexpr (std::is_integral_v<T> && sizeof(T) <= 2) {
        using Pair = std::conditional_t<sizeof(T) == 1, std::uint16_t, std::uint32_t>;
        alignas(sizeof(Offsets)) LaneOffset<Offsets> at[kLanes];
        std::memcpy(at, &offset, sizeof at);
        Int pairs;
        load_lane_words<Pair>(base, at, &pairs);
        first = voxel_in_words<T>(pairs, 0), second = voxel_in_words<T>(pairs, 1);
    } else {
        first = load_lanes(base, offset), second = load_lanes(base + 1, offset);
    }
}

// Four floats: one row of a tri-cubic footprint, one gradient, one table entry.
typedef float Float4 __attribute__((vector_size(4 * sizeof(float))));

// Lanes picked by transpose_rows(), numbered as in shuffle().
namespace transpose {
constexpr int kHalf = kLanes / 2;
// The first two floats (x, y) of the kHalf rows of four in a and b, then the last two.
constexpr int xy(int i) { return 4 * (i % kHalf) + i / kHalf; }
constexpr int zw(int i) { return xy(i) + 2; }
// The first halves of a and b, and their second halves.
constexpr int low_halves(int i) { return i < kHalf ? i : kLanes + i - kHalf; }
constexpr int high_halves(int i) { return low_halves(i) + kHalf; }
}  // namespace transpose

// kLanes rows of four floats, rows[i] the four values of lane i, as four vectors: lane i
// of column[c] holds rows[i][c]. `quads` holds the rows in lane order, kLanes / 4 per
// vector.
inline void transpose_rows(const Float quads[4], Float column[4]) {
    using namespace transpose;
    // First the two columns of a half of the lanes (x0..x7 y0..y7, and z, w with sixteen
    // lanes), then the halves joined.
    Float xy_lo = shuffle_by<xy>(quads[0], quads[1]),
          zw_lo = shuffle_by<zw>(quads[0], quads[1]);
    Float xy_hi = shuffle_by<xy>(quads[2], quads[3]),
          zw_hi = shuffle_by<zw>(quads[2], quads[3]);
    column[0] = shuffle_by<low_halves>(xy_lo, xy_hi);
    column[1] = shuffle_by<high_halves>(xy_lo, xy_hi);
    column[2] = shuffle_by<low_halves>(zw_lo, zw_hi);
    column[3] = shuffle_by<high_halves>(zw_lo, zw_hi);
}

// Lane i of column[c] holds base[offset[i] + c]: four neighbouring floats (a table
// entry's four channels) per lane with one load each.
template <LaneOffsets Offsets>
inline void load_lane_quads(const float* base, Offsets offset, Float column[4]) {
    alignas(sizeof(Offsets)) LaneOffset<Offsets> at[kLanes];
    std::memcpy(at, &offset, sizeof at);
    Float quads[4];
#if defined(__AVX512F__)
    // Inserted into the vectors in registers: rows stored to memory and read back as
    // whole vectors would wait for the stores to retire.
    for (int q = 0; q < 4; ++q) {
        __m512 v = _mm512_castps128_ps512(_mm_loadu_ps(base + at[4 * q]));
        v = _mm512_insertf32x4(v, _mm_loadu_ps(base + at[4 * q + 1]), 1);
        v = _mm512_insertf32x4(v, _mm_loadu_ps(base + at[4 * q + 2]), 2);
        v = _mm512_insertf32x4(v, _mm_loadu_ps(base + at[4 * q + 3]), 3);
        quads[q] = Float(v);
    }
#elif defined(__AVX__)
    for (int q = 0; q < 4; ++q) {
        __m256 v = _mm256_castps128_ps256(_mm_loadu_ps(base + at[2 * q]));
        quads[q] = Float(_mm256_insertf128_ps(v, _mm_loadu_ps(base + at[2 * q + 1]), 1));
    }
#else
    for (int i = 0; i < kLanes; ++i)
        std::memcpy(reinterpret_cast<float*>(quads) + 4 * i, base + at[i],
                    4 * sizeof(float));
#endif
    transpose_rows(quads, column);
}

constexpr int even_lane(int i) { return 2 * i; }
constexpr int odd_lane(int i) { return 2 * i + 1; }

// Lane i of column[c] holds float(base[offset[i] + c]) for c < 4: four neighbouring
// voxels per lane, with one load per lane where they fit 8 bytes (8- and 16-bit voxels).
template <typename T, LaneOffsets Offsets>
inline void load_lane_quads(const T* base, Offsets offset, Float column[4]) {
    if constexpr (std::is_same_v<T, float>) {
        load_lane_quads(static_cast<const float*>(base), offset, column);
    } else {
        static_assert(sizeof(T) <= 2);
        alignas(sizeof(Offsets)) LaneOffset<Offsets> at[kLanes];
        std::memcpy(at, &offset, sizeof at);
        // Four voxels per lane: one 32-bit word of 8-bit voxels, two of 16-bit ones.
        constexpr int kWords = sizeof(T);
        using Quad = std::conditional_t<kWords == 1, std::uint32_t, std::uint64_t>;
        Int v[kWords];
        load_lane_words<Quad>(base, at, v);
        if constexpr (kWords == 1) {
            for (int c = 0; c < 4; ++c) column[c] = voxel_in_words<T>(v[0], c);
        } else {
            // The lanes' first and second words, each holding two voxels.
            Int low = shuffle_by<even_lane>(v[0], v[1]);
            Int high = shuffle_by<odd_lane>(v[0], v[1]);
            column[0] = voxel_in_words<T>(low, 0), column[1] = voxel_in_words<T>(low, 1);
            column[2] = voxel_in_words<T>(high, 0),
            column[3] = voxel_in_words<T>(high, 1);
        }
    }
}

// Four consecutive voxels as floats.
template <typename T>
inline Float4 load4(const T* p) {
#if defined(__SSE4_1__)
    // GCC turns the generic conversion of narrow integers into byte extractions; these
    // are one widening load each.
    if constexpr (std::is_same_v<T, std::uint8_t> || std::is_same_v<T, std::uint16_t> ||
                  std::is_same_v<T, std::int16_t>) {
        __m128i raw;
        if constexpr (sizeof(T) == 1) {
            std::int32_t bytes;
            std::memcpy(&bytes, p, sizeof bytes);
            raw = _mm_cvtepu8_epi32(_mm_cvtsi32_si128(bytes));
        } else {
            __m128i words = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p));
            raw = std::is_signed_v<T> ? _mm_cvtepi16_epi32(words)
                                      : _mm_cvtepu16_epi32(words);
        }
        return Float4(_mm_cvtepi32_ps(raw));
    }
#endif
    return Float4{float(p[0]), float(p[1]), float(p[2]), float(p[3])};
}

}  // namespace volvis::simd
