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
    if (kCachedBytes > 0) {
        EXPECT_TRUE(c.data() == freed || d.data() == freed);
    }
    EXPECT_NE(c.data(), d.data());
    EXPECT_NE(c.data(), b.data());
    EXPECT_EQ(b[n - 1], 2.f);
    EXPECT_EQ(c[n - 1], 3.f);
    EXPECT_EQ(d[0], 4.f);
}

// Arrays grown across both thresholds: each block goes back the way it was made (a
// sanitizer build reports a block freed the wrong way), and those from
// kLargeArrayBytes on are page-aligned.
TEST(LargeArray, FreesEachBlockTheWayItWasMade) {
    LargeArray<std::uint8_t> array;
    for (std::size_t bytes : {kLargeArrayBytes - 1, kLargeArrayBytes, kHugePageBytes - 1,
                              kHugePageBytes, std::size_t(1000)}) {
        array.resize(bytes, 9);
        array.shrink_to_fit();
        ASSERT_EQ(array.size(), bytes);
        EXPECT_EQ(array.front(), 9);
        EXPECT_EQ(array.back(), 9);
        if (bytes >= kLargeArrayBytes) {
            EXPECT_EQ(reinterpret_cast<std::uintptr_t>(array.data()) % 4096, 0u) << bytes;
        }
    }
}

TEST(LargeArray, RefusesSizesBeyondTheAddressSpace) {
    LargeArrayAllocator<double> allocator;
    EXPECT_THROW(static_cast<void>(allocator.allocate(std::size_t(-1) / 4)),
                 std::bad_array_new_length);
}

}  // namespace
}  // namespace volvis
