// VoxelPairs: each voxel of an 8- or 16-bit volume beside its neighbour along z in one
// word, the voxel in the low half.
//
// The packet tri-linear filter reads a cell's eight corners lane by lane, each load
// inserted into a vector: four pairs of x neighbours per lane. From the pairs it reads
// two words per lane, the cell's rows at y and y + 1, each holding the corners at z and
// z + 1: half the loads, for a copy of twice the voxels' bytes. Where the copy stays in
// the last-level cache the MIP frames of bench/vtk_compare's views run 1.00-1.19x as
// fast (the 256^3 volumes, the walnut, the CT head); where it does not (512^3 uint16)
// 0.73-1.08x, and compositing, which reads the voxels beside (gradients, cell codes),
// 0.87-0.98x: both forms in one build, frame by frame in turns. So MIP alone takes
// them, for volumes whose pairs fit kLastLevelCacheBytes (mip_uses_voxel_pairs()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "volvis/util/large_arrays.h"
#include "volvis/volume/volume.h"

namespace volvis {

// The word holding a voxel of type T and its neighbour along z.
template <typename T>
using VoxelPair = std::conditional_t<sizeof(T) == 1, std::uint16_t, std::uint32_t>;
// The voxel types that have pairs.
template <typename T>
inline constexpr bool kHasVoxelPairs = std::is_integral_v<T> && sizeof(T) <= 2;

class VoxelPairs {
  public:
    // Whether `volume` can have pairs: 8 or 16 bits a voxel, and cells along x and z
    // (more than one voxel along both).
    static bool possible_for(const Volume& volume);
    // The bytes the pairs of `volume` take.
    static std::size_t bytes_for(const Volume& volume);

    // The pairs of `volume` (possible_for() must hold): word i holds voxel i and the
    // voxel one slice above it, or voxel i again in the last slice.
    explicit VoxelPairs(const Volume& volume);

    // Word i for voxel i (read with memcpy, as the volume's voxels are); T must be the
    // volume's voxel type.
    template <typename T>
    const VoxelPair<T>* words() const {
        static_assert(kHasVoxelPairs<T>);
        return reinterpret_cast<const VoxelPair<T>*>(bytes_.data());
    }
    std::size_t bytes() const { return bytes_.size(); }

  private:
    LargeArray<std::byte> bytes_;
};

}  // namespace volvis
