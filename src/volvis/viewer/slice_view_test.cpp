#include "volvis/viewer/slice_view.h"

#include <gtest/gtest.h>

#include <memory>

#include "volvis/render/renderer.h"

namespace volvis::viewer {
namespace {

// value = x + 3 y + 7 z in voxel indices: tri-linear interpolation reproduces it exactly,
// so each slice pixel's grey is known from the world point under it. The spacing differs
// per axis so that world and index coordinates differ.
constexpr Vec3i kDims{20, 16, 12};
constexpr Vec3f kSpacing{1.f, 1.5f, 2.f};

float ramp(Vec3f index) { return index.x + 3.f * index.y + 7.f * index.z; }

std::shared_ptr<const Volume> ramp_volume() {
    auto volume = std::make_shared<Volume>(kDims, VoxelType::Float32, kSpacing);
    for (int z = 0; z < kDims.z; ++z)
        for (int y = 0; y < kDims.y; ++y)
            for (int x = 0; x < kDims.x; ++x)
                volume->data<float>()[volume->index(x, y, z)] =
                    ramp(Vec3f(float(x), float(y), float(z)));
    volume->update_range();
    return volume;
}

Vec3f extent() { return Vec3f(kDims - Vec3i(1, 1, 1)) * kSpacing; }

TEST(SliceView, PixelsAreTheVolumesValuesOnThePlaneThroughTheCursor) {
    auto volume = ramp_volume();
    const float top = ramp(Vec3f(kDims - Vec3i(1, 1, 1)));
    const Vec3f cursor{7.f, 9.f, 9.f};
    for (SliceAxis axis : {SliceAxis::Sagittal, SliceAxis::Coronal, SliceAxis::Axial}) {
        SCOPED_TRACE(to_string(axis));
        SliceView slice(Scene{}, extent(), axis, default_slice_orientation(axis), cursor,
                        90, 70);
        Image image = render(volume, slice.scene());
        int inside = 0;
        for (int y = 0; y < image.height(); ++y)
            for (int x = 0; x < image.width(); ++x) {
                const Rgba& pixel = image.at(x, y);
                if (pixel.a == 0.f) continue;  // off the volume's box
                ++inside;
                Vec3f p = slice.world_point({float(x), float(y)});
                EXPECT_FLOAT_EQ(p[int(axis)], cursor[int(axis)]);
                ASSERT_NEAR(pixel.r * top, ramp(p / kSpacing), 1e-3f * top)
                    << x << "," << y;
            }
        // The box fills the image along one axis at least: most pixels show the slice.
        EXPECT_GT(inside, 90 * 70 / 3);
    }
}

TEST(SliceView, TheBoxFitsTheImageWithItsRightAndUpAxes) {
    SliceView axial(Scene{}, extent(), SliceAxis::Axial,
                    default_slice_orientation(SliceAxis::Axial), {0.f, 0.f, 5.f}, 200,
                    100);
    ImagePoint origin = axial.image_position({0.f, 0.f, 0.f});
    ImagePoint corner = axial.image_position(extent());
    // +x to the right, +y up (rows grow downwards).
    EXPECT_GT(corner.x, origin.x);
    EXPECT_LT(corner.y, origin.y);
    // 19 x 22.5 world units in 200 x 100 pixels: the height is the tighter fit.
    EXPECT_GT(origin.y - corner.y, 0.95f * 100.f);
    EXPECT_LE(origin.y - corner.y, 100.f);
    EXPECT_LT(corner.x - origin.x, 200.f);
    // Centred.
    EXPECT_NEAR(0.5f * (origin.x + corner.x), 99.5f, 1e-3f);
    EXPECT_NEAR(0.5f * (origin.y + corner.y), 49.5f, 1e-3f);

    SliceView coronal(Scene{}, extent(), SliceAxis::Coronal,
                      default_slice_orientation(SliceAxis::Coronal), {}, 100, 100);
    ImagePoint low = coronal.image_position({0.f, 0.f, 0.f});
    ImagePoint high = coronal.image_position({1.f, 0.f, 1.f});  // +x right, +z up
    EXPECT_GT(high.x, low.x);
    EXPECT_LT(high.y, low.y);
    SliceView sagittal(Scene{}, extent(), SliceAxis::Sagittal,
                       default_slice_orientation(SliceAxis::Sagittal), {}, 100, 100);
    low = sagittal.image_position({0.f, 0.f, 0.f});
    high = sagittal.image_position({0.f, 1.f, 1.f});  // +y right, +z up
    EXPECT_GT(high.x, low.x);
    EXPECT_LT(high.y, low.y);
}

TEST(SliceView, ImagePositionsAndWorldPointsAreInverse) {
    for (SliceAxis axis : {SliceAxis::Sagittal, SliceAxis::Coronal, SliceAxis::Axial}) {
        Vec3f cursor{3.f, 4.f, 5.f};
        SliceView slice(Scene{}, extent(), axis, default_slice_orientation(axis), cursor,
                        64, 48);
        Vec3f p{10.f, 12.f, 14.f};
        p[int(axis)] = cursor[int(axis)];
        Vec3f back = slice.world_point(slice.image_position(p));
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(back[a], p[a], 1e-3f) << to_string(axis);
    }
}

TEST(SliceView, TheCursorIsClampedIntoTheBoxAndOnlyWhatTheSlicerReadsKept) {
    Scene scene;
    scene.clip.crop = CropBox{{0.f, 0.f, 0.f}, {1.f, 1.f, 1.f}};
    scene.mode = RenderMode::Composite;
    scene.sampling.interpolation = Interpolation::Cubic;
    scene.view.zoom = 3.f;
    scene.transfer_function =
        TransferFunction1D({{0.f, {1, 0, 0, 0}}, {1.f, {1, 0, 0, 1}}});
    SliceView slice(scene, extent(), SliceAxis::Axial,
                    default_slice_orientation(SliceAxis::Axial), {0.f, 0.f, 100.f}, 32,
                    32);
    EXPECT_FLOAT_EQ(slice.world_point({0.f, 0.f}).z, extent().z);
    EXPECT_FALSE(slice.scene().clip.active());
    EXPECT_EQ(slice.scene().mode, RenderMode::Slicer);
    EXPECT_EQ(slice.scene().sampling.interpolation, Interpolation::Cubic);
    // The grey slicer: the transfer function and the 3D camera do not change the slice.
    Scene other = scene;
    other.transfer_function = {};
    other.view.zoom = 1.f;
    other.shading.model = ShadingModel::Gooch;
    EXPECT_EQ(
        SliceView(other, extent(), SliceAxis::Axial,
                  default_slice_orientation(SliceAxis::Axial), {0.f, 0.f, 100.f}, 32, 32)
            .scene(),
        slice.scene());
    scene.slicer.use_transfer_function = true;
    EXPECT_EQ(
        SliceView(scene, extent(), SliceAxis::Axial,
                  default_slice_orientation(SliceAxis::Axial), {0.f, 0.f, 100.f}, 32, 32)
            .scene()
            .transfer_function,
        scene.transfer_function);
}

void expect_axes(SliceOrientation o, Vec3f right, Vec3f up) {
    for (int a = 0; a < 3; ++a) {
        EXPECT_FLOAT_EQ(o.right[a], right[a]) << "right " << a;
        EXPECT_FLOAT_EQ(o.up[a], up[a]) << "up " << a;
    }
}

TEST(SliceView, SlicesTurnWithTheCamera) {
    // The default camera looks along +y with x right and z up: the coronal slice is its
    // image plane, the sagittal slice keeps z up.
    Camera front(ViewSettings{}, extent(), 100, 100);
    expect_axes(slice_orientation(SliceAxis::Coronal, front), {1, 0, 0}, {0, 0, 1});
    expect_axes(slice_orientation(SliceAxis::Sagittal, front), {0, 1, 0}, {0, 0, 1});
    // Up is the normal of the axial slice: what faces the viewer (-y) is up, seen from
    // below (looking along +z, as radiology shows axial slices), so x stays right.
    expect_axes(slice_orientation(SliceAxis::Axial, front), {1, 0, 0}, {0, -1, 0});
    // Rolled 180 degrees, as the CT head is shown: the coronal slice turns with it.
    ViewSettings rolled;
    rolled.roll = 180.f;
    Camera upside_down(rolled, extent(), 100, 100);
    expect_axes(slice_orientation(SliceAxis::Coronal, upside_down), {-1, 0, 0},
                {0, 0, -1});
    // Each orientation is a rotation of the default one's frame, not a mirror: right x up
    // is the direction towards the viewer, along the slice's normal.
    for (SliceAxis axis : {SliceAxis::Sagittal, SliceAxis::Coronal, SliceAxis::Axial}) {
        SliceOrientation o = slice_orientation(axis, upside_down);
        EXPECT_FLOAT_EQ(std::abs(cross(o.right, o.up)[int(axis)]), 1.f);
        EXPECT_GE(dot(cross(o.up, o.right), upside_down.forward()), -1e-6f);
    }
}

TEST(SliceView, SlicesAreMirroredAsTheCameraIs) {
    // A mirrored 3D view (a left-handed patient frame) shows +x on the image's left: so
    // do the slices whose image plane holds x, their pixels as their orientation says.
    ViewSettings view;
    view.mirror = true;
    const Camera camera(view, extent(), 100, 100);
    const Vec3f centre = extent() * 0.5f;
    const Vec3f towards_x = centre + Vec3f(5.f, 0.f, 0.f);
    ASSERT_LT(camera.image_position(towards_x)->x, 49.5f);
    for (SliceAxis axis : {SliceAxis::Coronal, SliceAxis::Axial}) {
        SCOPED_TRACE(to_string(axis));
        SliceOrientation o = slice_orientation(axis, camera);
        EXPECT_TRUE(o.mirror);
        expect_axes(o, {-1, 0, 0},
                    axis == SliceAxis::Coronal ? Vec3f{0, 0, 1} : Vec3f{0, -1, 0});
        SliceView slice(Scene{}, extent(), axis, o, centre, 100, 100);
        EXPECT_LT(slice.image_position(towards_x).x, 49.5f);
        EXPECT_GT(slice.image_position(centre - Vec3f(5.f, 0.f, 0.f)).x, 49.5f);
    }
    // Sagittal, across the view: +y right and +z up as unmirrored, seen mirrored (along
    // right x up = +x where the unmirrored slice looks along up x right = -x), so that
    // it is the unmirrored slice of the same patient stored right-handed.
    SliceOrientation sagittal = slice_orientation(SliceAxis::Sagittal, camera);
    EXPECT_TRUE(sagittal.mirror);
    expect_axes(sagittal, {0, 1, 0}, {0, 0, 1});
    // Unmirrored, nothing changes.
    EXPECT_FALSE(
        slice_orientation(SliceAxis::Coronal, Camera(ViewSettings{}, extent(), 100, 100))
            .mirror);
}

}  // namespace
}  // namespace volvis::viewer
