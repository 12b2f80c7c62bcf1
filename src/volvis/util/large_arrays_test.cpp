#include "volvis/util/large_arrays.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>

namespace volvis {
namespace {

TEST(LargeArray, PlacesHugeArraysOnHugePageBoundaries) {
    LargeArray<std::uint32_t> huge(3 * kHugePageBytes / sizeof(std::uint32_t) + 5);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(huge.data()) % kHugePageBytes, 0u);
    std::iota(huge.begin(), huge.end(), 0u);
    EXPECT_EQ(huge.back(), huge.size() - 1);
    // Growing past the capacity moves the values to a new block.
    huge.push_back(7);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(huge.data()) % kHugePageBytes, 0u);
    EXPECT_EQ(huge[huge.size() - 2], huge.size() - 2);
    EXPECT_EQ(huge.back(), 7u);
}

TEST(LargeArray, HandsEachLiveArrayItsOwnBlock) {
    // Arrays of one size made, freed and made again, some alive at once: a block given
    // back is handed out again, never one in use.
    const std::size_t n = kLargeArrayBytes / sizeof(float) + 100;
    LargeArray<float> a(n, 1.f), b(n, 2.f);
    EXPECT_NE(a.data(), b.data());
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a.data()) % 4096, 0u);
    const float* freed = a.data();
    a = LargeArray<float>();
    LargeArray<float> c(n, 3.f), d(n, 4.f);
#if !defined(__SANITIZE_ADDRESS__)  // where blocks are cached
    EXPECT_TRUE(c.data() == freed || d.data() == freed);
#endif
    EXPECT_NE(c.data(), d.data());
    EXPECT_NE(c.data(), b.data());
    EXPECT_EQ(b[n - 1], 2.f);
    EXPECT_EQ(c[n - 1], 3.f);
    EXPECT_EQ(d[0], 4.f);
}

TEST(LargeArray, KeepsSmallArraysInTheStandardAllocator) {
    LargeArray<float> small(1000, 2.5f);
    LargeArray<float> copy = small;
    EXPECT_EQ(copy, small);
    small.clear();
    small.shrink_to_fit();
    EXPECT_TRUE(small.empty());
    EXPECT_EQ(copy.size(), 1000u);
}

TEST(LargeArray, RefusesSizesBeyondTheAddressSpace) {
    LargeArrayAllocator<double> allocator;
    EXPECT_THROW(static_cast<void>(allocator.allocate(std::size_t(-1) / 4)),
                 std::bad_array_new_length);
}

}  // namespace
}  // namespace volvis
