#include "volvis/viewer/opening_view.h"

#include "volvis/render/lookup_tables.h"
#include "volvis/util/error.h"

namespace volvis::viewer {

float transmittance_to_centre(const Volume& volume,
                              const TransferFunction1D& transfer_function, int azimuth) {
    if (azimuth < 0 || azimuth >= 360 || azimuth % 90 != 0)
        throw Error(str_cat("opening view: azimuth ", azimuth, " is no side"));
    // The rays run along y from azimuth 0 and 180, along x from 90 and 270, towards the
    // axis's higher indices from 0 and 90.
    const int side = azimuth / 90, axis = side % 2 == 0 ? 1 : 0;
    const bool ascending = side < 2;
    const Vec3i dims = volume.dims();
    const Vec3f spacing = volume.spacing();
    // The renderer's table, with the opacity for a voxel's depth along the ray.
    const LookupTable1D table(transfer_function, volume.range().min, volume.range().max,
                              spacing[axis] / min_component(spacing));
    const int across = (axis + 1) % 3, other = (axis + 2) % 3;
    const int depth = dims[axis] / 2;
    double sum = 0.0;
    for (int b = 0; b < dims[other]; ++b)
        for (int a = 0; a < dims[across]; ++a) {
            float transmittance = 1.f;
            for (int k = 0; k < depth && transmittance > 0.f; ++k) {
                Vec3i voxel;
                voxel[across] = a, voxel[other] = b;
                voxel[axis] = ascending ? k : dims[axis] - 1 - k;
                transmittance *= 1.f - table.corrected_alpha(table.index(
                                           volume.value(voxel.x, voxel.y, voxel.z)));
            }
            sum += transmittance;
        }
    return float(sum / (double(dims[across]) * double(dims[other])));
}

ViewSettings opening_view(const Volume& volume,
                          const TransferFunction1D& transfer_function) {
    ViewSettings view;
    if (volume.has_patient_coordinates()) return view;
    const float usual = transmittance_to_centre(volume, transfer_function, 0);
    float best = usual + kOpeningViewGain;
    for (int azimuth : {90, 180, 270})
        if (float t = transmittance_to_centre(volume, transfer_function, azimuth);
            t > best)
            best = t, view.azimuth = float(azimuth);
    return view;
}

}  // namespace volvis::viewer
