// Storage for the large arrays that come and go while a volume is rendered: voxels,
// gradients, brick ranges and classifications, cell codes.
//
// Every fresh 4 KiB page faults when it is first written, and memory handed back to the
// system faults anew when it is mapped again, so every new iso value or transfer function
// would pay for the faults of its arrays (the 32 MB of cell codes of an isosurface of a
// 512^3 volume) before a value is computed: see BM_Edit in bench/kernels_benchmark.cpp.
// So arrays of kLargeArrayBytes and more are given back to a cache that the next array of
// the same size takes them from (up to kCachedBytes in all, oldest given back first), and
// arrays of 2 MiB and more lie on 2 MiB boundaries, advised as transparent huge pages
// (Linux's MADV_HUGEPAGE), which fault once per 2 MiB instead of once per 4 KiB.
// Sanitizer builds cache nothing, so that every use after a free is caught.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <new>
#include <vector>

namespace volvis {

constexpr std::size_t kLargeArrayBytes = std::size_t(64) << 10;
constexpr std::size_t kHugePageBytes = std::size_t(2) << 20;
// The most bytes of freed blocks kept for reuse.
#if defined(__SANITIZE_ADDRESS__)
constexpr std::size_t kCachedBytes = 0;
#else
constexpr std::size_t kCachedBytes = std::size_t(128) << 20;
#endif

// A block of at least `bytes` (kLargeArrayBytes or more), page-aligned and from
// kHugePageBytes on huge-page-aligned; std::bad_alloc if there is no such memory.
void* allocate_large_array(std::size_t bytes);
// Gives back a block from allocate_large_array(bytes).
void free_large_array(void* p, std::size_t bytes) noexcept;
// Keeps at most `bytes` of freed blocks from now on (never more than kCachedBytes), for
// callers held to a memory budget.
void limit_large_array_cache(std::size_t bytes);

template <typename T>
struct LargeArrayAllocator {
    using value_type = T;

    LargeArrayAllocator() = default;
    template <typename U>
    LargeArrayAllocator(const LargeArrayAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        if (n > std::numeric_limits<std::size_t>::max() / sizeof(T))
            throw std::bad_array_new_length();
        if (n * sizeof(T) < kLargeArrayBytes) return std::allocator<T>().allocate(n);
        return static_cast<T*>(allocate_large_array(n * sizeof(T)));
    }
    void deallocate(T* p, std::size_t n) noexcept {
        if (n * sizeof(T) < kLargeArrayBytes)
            std::allocator<T>().deallocate(p, n);
        else
            free_large_array(p, n * sizeof(T));
    }

    template <typename U>
    bool operator==(const LargeArrayAllocator<U>&) const noexcept {
        return true;
    }
};

// A std::vector whose storage, when large, comes from allocate_large_array().
template <typename T>
using LargeArray = std::vector<T, LargeArrayAllocator<T>>;

}  // namespace volvis
