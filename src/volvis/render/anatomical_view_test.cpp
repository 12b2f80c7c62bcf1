// The default view of a volume in a patient's frame: from anterior, superior up, the
// patient's left on the image's right (3D Slicer's anterior view), whichever way the
// voxels are stored, mirrored files (a left-handed frame) included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <span>

#include "volvis/render/camera.h"
#include "volvis/render/renderer.h"
#include "volvis/scene/resolve_scene.h"

namespace volvis {
namespace {

constexpr Vec3i kDims{24, 20, 16};
const Vec3f kSpacing{1.f, 1.25f, 1.5f};

// A volume stored along `axes` whose voxels hold value(d), d the voxel's position in the
// patient (LPS, millimetres) from the volume's centre: the truth is where each voxel
// lies in the patient, however the voxels are stored.
template <typename Value>
Volume stored_along(const std::array<Vec3d, 3>& axes, Value value) {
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
                v.data<std::uint8_t>()[v.index(x, y, z)] =
                    value(patient(Vec3d(x, y, z)) - centre);
            }
    v.update_range();
    return v;
}

// 20, plus 180 in the patient's superior half and 50 in the left half.
Volume phantom(const std::array<Vec3d, 3>& axes) {
    return stored_along(axes, [](Vec3d d) {
        return std::uint8_t(20 + (d.z > 0 ? 180 : 0) + (d.x > 0 ? 50 : 0));
    });
}

// Dim tissue (30) with a bright ball (250) on the patient's left, high up, and a fainter
// one (120) anterior and low, so that no flip or turn maps the anatomy onto itself.
Volume blobs(const std::array<Vec3d, 3>& axes) {
    return stored_along(axes, [](Vec3d d) {
        if (length(d - Vec3d(6, 0, 5)) < 4.5) return std::uint8_t(250);
        if (length(d - Vec3d(0, -6, -5)) < 4.0) return std::uint8_t(120);
        return std::uint8_t(30);
    });
}

struct Halves {
    double top = 0, bottom = 0, left = 0, right = 0;
};

// The brightness of each half of a MIP of the volume in `view` (its default view).
Image render_view(const Volume& volume, RenderMode mode, const ViewSettings& view = {}) {
    Scene scene;
    scene.view = view;
    scene.mode = mode;
    scene.image.width = scene.image.height = 64;
    return render(std::make_shared<const Volume>(volume), scene);
}

Halves mip_halves(const Volume& volume, const ViewSettings& view = {}) {
    Image image = render_view(volume, RenderMode::Mip, view);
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

// Direction matrices of determinant -1: mirrored files.
const Stored kMirroredAxes[] = {
    {"LAS (FSL's MNI152, diag(-2, 2, 2) in RAS)", {{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}}}},
    {"RPS (i flipped alone)", {{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}},
    {"LPI (k flipped alone)", {{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}}}},
    {"PIL (sagittal, mirrored)", {{{0, 1, 0}, {0, 0, -1}, {1, 0, 0}}}},
};

const std::span<const Stored> kEveryStorage[] = {kProperAxes, kMirroredAxes};

TEST(AnatomicalView, SuperiorUpAndTheLeftOnTheRight) {
    for (std::span<const Stored> stored : kEveryStorage)
        for (const Stored& s : stored) {
            SCOPED_TRACE(s.name);
            Halves h = mip_halves(phantom(s.axes));
            EXPECT_GT(h.top, 1.5 * h.bottom);
            EXPECT_GT(h.right, 1.1 * h.left);
        }
}

TEST(AnatomicalView, MirrorsExactlyTheLeftHandedFrames) {
    for (const Stored& s : kProperAxes)
        EXPECT_FALSE(resolve_scene(Scene{}, phantom(s.axes)).view.mirror) << s.name;
    for (const Stored& s : kMirroredAxes) {
        EXPECT_TRUE(resolve_scene(Scene{}, phantom(s.axes)).view.mirror) << s.name;
        // What the viewer's Reset view returns to.
        EXPECT_EQ(resolve_view(ViewSettings{}, phantom(s.axes)),
                  resolve_scene(Scene{}, phantom(s.axes)).view);
    }
    // A mirror asked for flips the anatomical image: the left on the left.
    Scene mirrored;
    mirrored.view.mirror = true;
    EXPECT_FALSE(resolve_scene(mirrored, phantom(kMirroredAxes[0].axes)).view.mirror);
    EXPECT_TRUE(resolve_scene(mirrored, phantom(kProperAxes[1].axes)).view.mirror);
}

// The centre of the pixels of a MIP brighter than the bright ball's half.
ImagePoint bright_centre(const Image& image) {
    double x = 0, y = 0, n = 0;
    for (int j = 0; j < image.height(); ++j)
        for (int i = 0; i < image.width(); ++i)
            if (image.at(i, j).r > 0.75f) x += i, y += j, n += 1;
    EXPECT_GT(n, 0);
    return {float(x / n), float(y / n)};
}

TEST(AnatomicalView, TheBallOnThePatientsLeftLiesOnTheViewersRight) {
    // Seen from anterior (3D Slicer's anterior view) the patient's left is on the
    // viewer's right and superior is up, whichever hand the file's frame has.
    for (std::span<const Stored> stored : kEveryStorage)
        for (const Stored& s : stored) {
            SCOPED_TRACE(s.name);
            ImagePoint ball = bright_centre(render_view(blobs(s.axes), RenderMode::Mip));
            EXPECT_GT(ball.x, 36.f);
            EXPECT_LT(ball.y, 28.f);
        }
    // Azimuth 180 looks from posterior, superior still up: the left on the viewer's left.
    ViewSettings from_behind;
    from_behind.azimuth = 180.f;
    for (const Stored& s : kMirroredAxes) {
        SCOPED_TRACE(s.name);
        ImagePoint ball =
            bright_centre(render_view(blobs(s.axes), RenderMode::Mip, from_behind));
        EXPECT_LT(ball.x, 28.f);
        EXPECT_LT(ball.y, 28.f);
    }
}

TEST(AnatomicalView, MirroredAndProperFilesOfOnePatientRenderAlike) {
    // The same anatomy stored along RAS and along LAS (i flipped, the voxels reordered
    // to match): the same images, shaded too, from the front and from anywhere else.
    const Volume proper = blobs(kProperAxes[1].axes),
                 mirrored = blobs(kMirroredAxes[0].axes);
    ViewSettings turned;
    turned.azimuth = 35.f;
    turned.elevation = 20.f;
    turned.roll = 10.f;
    for (const ViewSettings& view : {ViewSettings{}, turned})
        for (RenderMode mode :
             {RenderMode::Mip, RenderMode::Composite, RenderMode::Isosurface}) {
            SCOPED_TRACE(to_string(mode));
            const Image a = render_view(proper, mode, view);
            const Image b = render_view(mirrored, mode, view);
            float largest = 0.f;
            for (int y = 0; y < 64; ++y)
                for (int x = 0; x < 64; ++x) {
                    const Rgba p = a.at(x, y), q = b.at(x, y);
                    for (float d : {p.r - q.r, p.g - q.g, p.b - q.b, p.a - q.a})
                        largest = std::max(largest, std::abs(d));
                }
            EXPECT_LT(largest, 2.f / 255.f);
        }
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
