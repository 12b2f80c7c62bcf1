#include "volvis/sample/voxel_pairs.h"

#include <cstring>

#include "volvis/util/error.h"

namespace volvis {

bool VoxelPairs::possible_for(const Volume& volume) {
    const Vec3i d = volume.dims();
    return visit_voxel_type(volume.type(),
                            [](auto tag) { return kHasVoxelPairs<decltype(tag)>; }) &&
           d.x > 1 && d.z > 1;
}

std::size_t VoxelPairs::bytes_for(const Volume& volume) {
    return 2 * volume.bytes().size();
}

VoxelPairs::VoxelPairs(const Volume& volume) {
    if (!possible_for(volume)) throw Error("VoxelPairs: not for this volume");
    visit_voxel_type(volume.type(), [&](auto tag) {
        using T = decltype(tag);
        if constexpr (kHasVoxelPairs<T>) {
            using Word = VoxelPair<T>;
            using Unsigned = std::make_unsigned_t<T>;
            const T* voxels = volume.data<T>();
            const std::size_t count = volume.voxel_count();
            const std::size_t slice = std::size_t(volume.dims().x) * volume.dims().y;
            bytes_.resize(count * sizeof(Word));
            std::byte* out = bytes_.data();
            for (std::size_t i = 0; i < count; ++i) {
                const T above = i + slice < count ? voxels[i + slice] : voxels[i];
                const Word word = Word(Word(Unsigned(voxels[i])) |
                                       Word(Word(Unsigned(above)) << (8 * sizeof(T))));
                std::memcpy(out + i * sizeof(Word), &word, sizeof word);
            }
        }
    });
}

}  // namespace volvis
