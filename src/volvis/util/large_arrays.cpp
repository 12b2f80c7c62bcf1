#include "volvis/util/large_arrays.h"

#include <algorithm>
#include <cstdlib>
#include <mutex>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace volvis {

namespace {

constexpr std::size_t kPageBytes = 4096;

// The size of the block that holds `bytes`: whole pages, or whole huge pages.
std::size_t block_bytes(std::size_t bytes) {
    const std::size_t unit = bytes < kHugePageBytes ? kPageBytes : kHugePageBytes;
    const std::size_t rounded = (bytes + unit - 1) / unit * unit;
    if (rounded < bytes) throw std::bad_alloc();
    return rounded;
}

// Freed blocks, kept for the next arrays of their size.
class BlockCache {
  public:
    void* take(std::size_t bytes) {
        std::lock_guard lock(mutex_);
        auto it = std::find_if(blocks_.begin(), blocks_.end(),
                               [bytes](const Block& b) { return b.bytes == bytes; });
        if (it == blocks_.end()) return nullptr;
        void* p = it->p;
        cached_ -= it->bytes;
        blocks_.erase(it);
        return p;
    }
    // Keeps block p of `bytes`, freeing the oldest blocks to make room.
    void keep(void* p, std::size_t bytes) {
        std::lock_guard lock(mutex_);
        if (bytes > limit_) return std::free(p);
        drop_beyond(limit_ - bytes);
        blocks_.push_back({p, bytes});
        cached_ += bytes;
    }
    void limit(std::size_t bytes) {
        std::lock_guard lock(mutex_);
        limit_ = std::min(limit_, bytes);
        drop_beyond(limit_);
    }

  private:
    // Frees the oldest blocks until at most `bytes` are kept.
    void drop_beyond(std::size_t bytes) {
        while (cached_ > bytes) {
            std::free(blocks_.front().p);
            cached_ -= blocks_.front().bytes;
            blocks_.erase(blocks_.begin());
        }
    }

    struct Block {
        void* p;
        std::size_t bytes;
    };
    std::mutex mutex_;
    std::vector<Block> blocks_;  // oldest first
    std::size_t cached_ = 0;
    std::size_t limit_ = kCachedBytes;
};

// Never destroyed: arrays in static objects may be freed after every other static.
BlockCache& block_cache() {
    static BlockCache* cache = new BlockCache;
    return *cache;
}

}  // namespace

void* allocate_large_array(std::size_t bytes) {
    const std::size_t size = block_bytes(bytes);
    if (void* p = block_cache().take(size)) return p;
    const bool huge = size >= kHugePageBytes;
    void* p = std::aligned_alloc(huge ? kHugePageBytes : kPageBytes, size);
    if (!p) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
    // Advice only: where transparent huge pages are off the memory works as it is.
    if (huge) madvise(p, size, MADV_HUGEPAGE);
#endif
    return p;
}

void free_large_array(void* p, std::size_t bytes) noexcept {
    block_cache().keep(p, block_bytes(bytes));
}

void limit_large_array_cache(std::size_t bytes) { block_cache().limit(bytes); }

}  // namespace volvis
