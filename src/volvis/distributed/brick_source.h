// Where the voxels of a volume read brick by brick come from: a file stored raw, read by
// offsets (raw_source()), or a Zarr store, read chunk by chunk with the ranges it records
// for its chunks.
#pragma once

#include <optional>
#include <string>

#include "volvis/distributed/kd_split.h"
#include "volvis/io/ome_zarr.h"
#include "volvis/io/raw_source.h"
#include "volvis/volume/volume.h"

namespace volvis::distributed {

class BrickSource {
  public:
    virtual ~BrickSource() = default;
    virtual Vec3i dims() const = 0;
    virtual VoxelType type() const = 0;
    virtual Vec3f spacing() const = 0;
    // Where the volume lies, from the file's header, as read_volume() gives it.
    virtual std::optional<Orientation> orientation() const = 0;
    // The file named for the volume, for messages.
    virtual const std::string& path() const = 0;
    // The files its voxels are read from (which no output may replace).
    virtual io::FileList files() const = 0;
    // The voxels `box` (native byte order, range updated). Throws Error naming the file.
    virtual Volume read(const VoxelBox& box) const = 0;
    // A range that holds the voxels of `box`, where the source knows one without reading
    // them; {+inf, -inf} for a box with no finite voxel.
    virtual std::optional<ValueRange> range(const VoxelBox&) const {
        return std::nullopt;
    }
};

class RawBrickSource final : public BrickSource {
  public:
    RawBrickSource(std::string path, io::RawSource source, const io::ReadOptions& options)
        : path_(std::move(path)), source_(std::move(source)), options_(options) {}
    Vec3i dims() const override { return source_.layout.dims; }
    VoxelType type() const override { return source_.layout.type; }
    Vec3f spacing() const override { return source_.layout.spacing; }
    std::optional<Orientation> orientation() const override {
        return source_.orientation;
    }
    const std::string& path() const override { return path_; }
    io::FileList files() const override;
    Volume read(const VoxelBox& box) const override;

  private:
    std::string path_;
    io::RawSource source_;
    io::ReadOptions options_;
};

// Level 0 of a store (ZarrStore::open(): a group, one of its levels, or an array).
class ZarrBrickSource final : public BrickSource {
  public:
    ZarrBrickSource(std::string path, const io::ReadOptions& options);
    Vec3i dims() const override { return level().dims; }
    VoxelType type() const override { return level().type; }
    Vec3f spacing() const override { return level().spacing; }
    std::optional<Orientation> orientation() const override {
        return io::orientation_of(level());
    }
    const std::string& path() const override { return path_; }
    io::FileList files() const override { return metadata_; }
    Volume read(const VoxelBox& box) const override;
    std::optional<ValueRange> range(const VoxelBox& box) const override;

  private:
    const io::ZarrLevel& level() const { return store_.level(0); }

    std::string path_;
    io::ReadOptions options_;
    io::FileList metadata_;
    io::ZarrStore store_;
};

}  // namespace volvis::distributed
