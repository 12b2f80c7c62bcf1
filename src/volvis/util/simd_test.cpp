#include "volvis/util/simd.h"

#include <gtest/gtest.h>

#include <vector>

namespace volvis::simd {
namespace {

constexpr unsigned kAllLanes = (1u << kLanes) - 1;
// Masks whose lanes follow the bits of these words (those of the lanes there are).
const unsigned kMaskBits[] = {0u,
                              1u,
                              1u << (kLanes - 1),
                              kAllLanes,
                              0x5a5au & kAllLanes,
                              0x0ff0u & kAllLanes,
                              0x8421u & kAllLanes,
                              0x7ffeu & kAllLanes};

Mask lanes_of(unsigned b) {
    Mask m{};
    for (int i = 0; i < kLanes; ++i) m[i] = (b >> i) & 1u ? -1 : 0;
    return m;
}

TEST(SimdLanes, BitsAndMasksAreOneAnother) {
    for (unsigned b : kMaskBits) {
        const Mask m = lanes_of(b);
        EXPECT_EQ(bits(m), b);
        EXPECT_EQ(bits(mask_of(b)), b);
        EXPECT_EQ(count(m), __builtin_popcount(b));
        EXPECT_EQ(all(m), b == kAllLanes);
    }
}

TEST(SimdLanes, CompressPacksTheSetLanesInOrderAndExpandPutsThemBack) {
    Int v;
    Float f;
    for (int i = 0; i < kLanes; ++i) v[i] = 100 + i, f[i] = 0.5f + float(i);
    for (unsigned b : kMaskBits) {
        const Mask m = lanes_of(b);
        const Int packed = compress(m, v);
        std::vector<int> expected;
        for (int i = 0; i < kLanes; ++i)
            if (b >> i & 1u) expected.push_back(100 + i);
        for (int i = 0; i < kLanes; ++i)
            EXPECT_EQ(packed[i], i < int(expected.size()) ? expected[std::size_t(i)] : 0)
                << "mask " << b << " lane " << i;
        // The first lanes of a vector, spread over the set lanes of m in order.
        const Float spread = expand(m, f);
        for (int i = 0, n = 0; i < kLanes; ++i) {
            if (b >> i & 1u)
                EXPECT_EQ(spread[i], 0.5f + float(n++)) << "mask " << b << " lane " << i;
            else
                EXPECT_EQ(spread[i], 0.f) << "mask " << b << " lane " << i;
        }
    }
}

TEST(SimdLanes, PermuteAndShiftDownMoveLanes) {
    Float f;
    Int v, reversed;
    for (int i = 0; i < kLanes; ++i)
        f[i] = float(i) * 2.f, v[i] = i * 3, reversed[i] = kLanes - 1 - i;
    const Float back = permute(f, reversed);
    const Int twice = permute(v, (lane_index() * 2) & (kLanes - 1));
    for (int i = 0; i < kLanes; ++i) {
        EXPECT_EQ(back[i], float(kLanes - 1 - i) * 2.f);
        EXPECT_EQ(twice[i], (i * 2 % kLanes) * 3);
    }
    for (int s = 0; s < kLanes; ++s) {
        const Int down = shift_down(v, s);
        const Float down_f = shift_down(f, s);
        for (int i = 0; i < kLanes; ++i) {
            EXPECT_EQ(down[i], i + s < kLanes ? (i + s) * 3 : 0) << s << " " << i;
            EXPECT_EQ(down_f[i], i + s < kLanes ? float(i + s) * 2.f : 0.f)
                << s << " " << i;
        }
    }
}

// Every entry of tables of distinct values, the tables starting at each byte alignment:
// from each entry on, the lanes read entries 13 apart (wrapping), so that each entry,
// the first and the last included, is read in every lane.
template <typename T>
void expect_gathers_every_entry() {
    for (int alignment = 0; alignment < 4; ++alignment)
        for (int size : {1, 5, 67}) {
            std::vector<T> storage(std::size_t(size + alignment));
            const T* table = storage.data() + alignment;
            for (int i = 0; i < size; ++i)
                storage[std::size_t(i + alignment)] =
                    T(std::is_signed_v<T> ? 37 * i - 128 : 7 * i + 3);
            for (int first = 0; first < size; ++first) {
                Int index;
                for (int lane = 0; lane < kLanes; ++lane)
                    index[lane] = (first + lane * 13) % size;
                const Float v = gather_lanes(table, index);
                for (int lane = 0; lane < kLanes; ++lane)
                    ASSERT_EQ(v[lane], float(table[index[lane]]))
                        << alignment << " " << size << " " << lane;
            }
        }
}

TEST(SimdLanes, GatherLanesReadsEachEntryOfSmallTables) {
    expect_gathers_every_entry<std::uint8_t>();
    expect_gathers_every_entry<std::int8_t>();
    expect_gathers_every_entry<float>();
}

}  // namespace
}  // namespace volvis::simd
