// The default view of a volume in a patient's frame: from anterior, superior up, the
// patient's left on the image's right (3D Slicer's anterior view), whichever way the
// voxels are stored.
#include <gtest/gtest.h>

#include <memory>

#include "volvis/render/renderer.h"
#include "volvis/scene/resolve_scene.h"

namespace volvis {
namespace {

constexpr Vec3i kDims{24, 20, 16};
const Vec3f kSpacing{1.f, 1.25f, 1.5f};

// A volume stored along `axes` whose voxels hold 20, plus 180 in the patient's superior
// half and 50 in the left half: the truth is where each voxel lies in the patient.
Volume phantom(const std::array<Vec3d, 3>& axes) {
    Volume v(kDims, VoxelType::UInt8, kSpacing);
    Orientation o;
    o.axes = axes;
    o.origin = {-7, 12, 40};
    v.set_orientation(o);
    auto patient = [&](Vec3d index) {
        Vec3d p = o.origin;
        for (int a = 0; a < 3; ++a)
            p += o.axes[std::size_t(a)] * (index[a] * kSpacing[a]);
        return p;
    };
    const Vec3d centre = patient(Vec3d(kDims - Vec3i(1, 1, 1)) * 0.5);
    for (int z = 0; z < kDims.z; ++z)
        for (int y = 0; y < kDims.y; ++y)
            for (int x = 0; x < kDims.x; ++x) {
                Vec3d d = patient(Vec3d(x, y, z)) - centre;
                v.data<std::uint8_t>()[v.index(x, y, z)] =
                    std::uint8_t(20 + (d.z > 0 ? 180 : 0) + (d.x > 0 ? 50 : 0));
            }
    v.update_range();
    return v;
}

struct Halves {
    double top = 0, bottom = 0, left = 0, right = 0;
};

// The brightness of each half of a MIP of the volume in `view` (its default view).
Halves mip_halves(const Volume& volume, const ViewSettings& view = {}) {
    Scene scene;
    scene.view = view;
    scene.mode = RenderMode::Mip;
    scene.image.width = scene.image.height = 64;
    Image image = render(std::make_shared<const Volume>(volume), scene);
    Halves h;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            double v = image.at(x, y).r;
            (y < 32 ? h.top : h.bottom) += v;
            (x < 32 ? h.left : h.right) += v;
        }
    return h;
}

struct Stored {
    const char* name;
    std::array<Vec3d, 3> axes;
};

const Stored kProperAxes[] = {
    {"LPS (DICOM axial)", {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}},
    {"RAS (NIfTI's identity)", {{{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}}}},
    {"LAI (flipped: j anterior, k inferior)", {{{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}}},
    {"LIP (coronal)", {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}}},
    {"PIR (sagittal)", {{{0, 1, 0}, {0, 0, -1}, {-1, 0, 0}}}},
};

TEST(AnatomicalView, SuperiorUpAndTheLeftOnTheRight) {
    for (const Stored& s : kProperAxes) {
        SCOPED_TRACE(s.name);
        Halves h = mip_halves(phantom(s.axes));
        EXPECT_GT(h.top, 1.5 * h.bottom);
        EXPECT_GT(h.right, 1.1 * h.left);
    }
}

TEST(AnatomicalView, SuperiorUpForAMirroredDirectionMatrix) {
    // Determinant -1: the renderer's frame cannot mirror, so only superior-up holds (the
    // left appears on the image's left).
    Halves h = mip_halves(phantom({{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}}}));
    EXPECT_GT(h.top, 1.5 * h.bottom);
}

TEST(AnatomicalView, ThePhantomWithoutOrientationKeepsTheVolumeOrbit) {
    // Stored RAS, but without the orientation that says so: the orbit looks along +y
    // with +z up, from the patient's posterior.
    Volume v = phantom(kProperAxes[1].axes);
    v.set_orientation(std::nullopt);
    Scene resolved = resolve_scene(Scene{}, v);
    EXPECT_EQ(resolved.view, ViewSettings{});
    Halves h = mip_halves(v);
    EXPECT_GT(h.top, 1.5 * h.bottom);
    EXPECT_GT(h.left, 1.1 * h.right);  // seen from behind
}

TEST(AnatomicalView, LeavesLookAtsAndLpsVolumesAlone) {
    Volume lps = phantom(kProperAxes[0].axes);
    Scene scene;
    scene.view.azimuth = 30.f;
    EXPECT_EQ(resolve_scene(scene, lps).view, scene.view);  // already the patient's orbit
    Volume ras = phantom(kProperAxes[1].axes);
    scene.view.look_at = LookAt{{0, -50, 0}, {1, 1, 1}, {0, 0, 1}};
    EXPECT_EQ(resolve_scene(scene, ras).view, scene.view);
    Volume scanner = ras;
    Orientation o = *ras.orientation();
    o.patient = false;  // no anatomy to orient by
    scanner.set_orientation(o);
    EXPECT_EQ(resolve_scene(Scene{}, scanner).view, ViewSettings{});
}

TEST(AnatomicalView, AzimuthTurnsAboutTheSuperiorAxis) {
    // Azimuth 180 looks from posterior: the left half moves to the image's left.
    ViewSettings view;
    view.azimuth = 180.f;
    Halves h = mip_halves(phantom(kProperAxes[1].axes), view);
    EXPECT_GT(h.left, 1.1 * h.right);
    EXPECT_GT(h.top, 1.5 * h.bottom);
}

}  // namespace
}  // namespace volvis
