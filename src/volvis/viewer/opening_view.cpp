#include "volvis/viewer/opening_view.h"

#include <algorithm>

#include "volvis/render/lookup_tables.h"
#include "volvis/util/error.h"

namespace volvis::viewer {

float transmittance_to_centre(const Volume& volume,
                              const TransferFunction1D& transfer_function, int azimuth) {
    // The axis the rays run along, and whether they run towards its higher indices.
    int axis = 0;
    bool ascending = true;
    switch (azimuth) {
        case 0:
            axis = 1, ascending = true;
            break;
        case 90:
            axis = 0, ascending = true;
            break;
        case 180:
            axis = 1, ascending = false;
            break;
        case 270:
            axis = 0, ascending = false;
            break;
        default:
            throw Error(str_cat("opening view: azimuth ", azimuth, " is no side"));
    }
    const Vec3i dims = volume.dims();
    const Vec3f spacing = volume.spacing();
    const float step = spacing[axis] / min_component(spacing);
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
                const float alpha =
                    transfer_function.evaluate(volume.value(voxel.x, voxel.y, voxel.z)).a;
                transmittance *= 1.f - correct_opacity(std::clamp(alpha, 0.f, 1.f), step);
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
