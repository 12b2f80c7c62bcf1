// LoadedVolume: a volume as the viewer holds it, with what its panels draw, all computed
// once when it is opened (on a background thread, so the window stays responsive), and a
// coarser resolution level of it that frames render from while the user drags.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "volvis/io/volume_io.h"
#include "volvis/render/renderer.h"
#include "volvis/viewer/active_preset.h"
#include "volvis/viewer/joint_histogram.h"
#include "volvis/viewer/opening_view.h"
#include "volvis/volume/statistics.h"

namespace volvis::viewer {

struct LoadedVolume {
    std::string name;  // the path or builtin:NAME it was opened from
    // The volume and what its frames reuse; only the render worker's thread renders
    // with it once it is handed over. For a large OME-Zarr store, a level of its pyramid
    // until the full resolution is loaded (`full_resolution`).
    std::shared_ptr<FrameCache> frames;
    // The level of half that size along each axis (the store's next pyramid level, or
    // frames' volume averaged over 2x2x2 blocks, io::downsample_2x), with the same value
    // range; null where an axis has a single voxel. Once a large store's full
    // resolution has loaded (VolumeLoader), its preview level.
    std::shared_ptr<FrameCache> coarse_frames;
    // The full resolution's world box, (dims - 1) * spacing, and its smallest spacing:
    // every level renders the scene in this box (level_job).
    Vec3f world_extent;
    float world_spacing = 1.f;
    bool full_resolution = true;
    Histogram1D histogram;           // under the 1D transfer-function editor
    JointHistogram joint_histogram;  // under the 2D one
    DataDrivenPresets presets;       // the opening functions and the preset boxes'
    ViewSettings view;               // the opening view (opening_view.h)
};

// Bins of the editors' histograms.
constexpr int kHistogramBins = 256;
constexpr int kJointGradientBins = 128;

// Reads the volume (io::read_volume, so the same names and options as the other
// commands), makes or reads its coarse level and derives the histograms, gradients,
// data-driven presets and the view the opening transfer function shows the volume best
// from; throws Error as read_volume does. An OME-Zarr group whose full
// resolution has more than `preview_voxels` voxels opens at its preview_level() instead
// (load_store_level), for load_full_resolution() to finish.
constexpr std::uint64_t kPreviewVoxels = std::uint64_t(1) << 24;  // 256^3
LoadedVolume load_volume(const std::string& name, const io::ReadOptions& options,
                         std::uint64_t preview_voxels = kPreviewVoxels);

// For a `loaded` volume that is not full_resolution: the frames of the finest level of
// its store whose voxels fit options.max_memory (the full resolution unless that exceeds
// it), without gradients or statistics, which the preview's stand for. Throws Error as
// read_volume does.
std::shared_ptr<FrameCache> load_full_resolution(const LoadedVolume& loaded,
                                                 const io::ReadOptions& options);

// For an OME-Zarr group with a pyramid whose level 0 has more than `max_voxels` voxels,
// the finest level with at most that many (or the coarsest); none otherwise (any other
// volume).
std::optional<int> preview_level(const std::string& name, const io::ReadOptions& options,
                                 std::uint64_t max_voxels = kPreviewVoxels);

// Level `level` of the OME-Zarr group `name` as a LoadedVolume whose world box is level
// 0's (full_resolution false unless `level` is 0), its coarse level the next one (or,
// for the last, the level averaged as load_volume does), its statistics its own; throws
// Error as read_volume does.
LoadedVolume load_store_level(const std::string& name, const io::ReadOptions& options,
                              int level);

// What renders `scene` (resolved for the full resolution) at volume level
// `volume_level` (QualityLevel::volume_level): the frames of that level, and the scene
// made for them. Where the level lacks a coarse copy, the volume itself renders with
// twice the step instead, which takes as many samples.
struct LevelJob {
    std::shared_ptr<FrameCache> frames;
    Scene scene;
};
LevelJob level_job(const LoadedVolume& loaded, const Scene& scene, int volume_level);

// `scene` for a volume `level` that covers the world box `world_extent` of a volume of
// smallest spacing `world_spacing` at a coarser resolution (its voxel i at world i
// times its spacing): the same camera (as a look-at, its zoom scaled to the level's box)
// and opacities per reference step of the level's spacing that let as much light through
// per world length. Unchanged when the level is that volume's resolution.
Scene scene_for_level(const Scene& scene, Vec3f world_extent, float world_spacing,
                      const Volume& level);

}  // namespace volvis::viewer
