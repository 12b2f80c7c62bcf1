// The levels of an OME-Zarr pyramid: 2x2x2 means (ome_zarr.h).
#include <cmath>
#include <cstdint>

#include "volvis/io/ome_zarr.h"
#include "volvis/util/thread_pool.h"

namespace volvis::io {

Volume downsample_2x(const Volume& volume) {
    const Vec3i in = volume.dims();
    const Vec3i out_dims{(in.x + 1) / 2, (in.y + 1) / 2, (in.z + 1) / 2};
    Volume out(out_dims, volume.type(), volume.spacing() * 2.f);
    visit_voxel_type(volume.type(), [&](auto t) {
        using T = decltype(t);
        const T* src = volume.data<T>();
        T* dst = out.data<T>();
        parallel_ranges(out_dims.z, [&](int z_begin, int z_end) {
            for (int z = z_begin; z < z_end; ++z)
                for (int y = 0; y < out_dims.y; ++y)
                    for (int x = 0; x < out_dims.x; ++x) {
                        // The block's voxels that exist: one instead of two along an
                        // axis where an odd dimension ends.
                        double sum = 0;
                        int count = 0;
                        for (int k = 2 * z; k < std::min(2 * z + 2, in.z); ++k)
                            for (int j = 2 * y; j < std::min(2 * y + 2, in.y); ++j)
                                for (int i = 2 * x; i < std::min(2 * x + 2, in.x); ++i) {
                                    sum += double(src[volume.index(i, j, k)]);
                                    ++count;
                                }
                        double mean = sum / count;
                        if constexpr (std::is_integral_v<T>) mean = std::round(mean);
                        dst[out.index(x, y, z)] = T(mean);
                    }
        });
    });
    out.update_range();
    return out;
}

}  // namespace volvis::io
