// OME-Zarr: volumes as Zarr v2 arrays of chunks, one file per chunk, with a pyramid of
// levels each half the size of the one before, described by OME-NGFF 0.4 "multiscales".
// napari and every Zarr reader open these stores; VolVis reads them whole (read_ome_zarr)
// or one chunk at a time (ZarrStore), as an out-of-core renderer will.
//
// What is written (write_ome_zarr), to a folder that must not exist yet:
//   OUT/.zgroup, OUT/.zattrs      the group, with "multiscales" (axes z, y, x; the scale
//                                 of level k is the spacing times 2^k; for a volume
//                                 whose axes are x, y and z, the translation of level k
//                                 is the centre of its voxel 0: the origin moved on by
//                                 (2^k - 1) / 2 voxels of level 0)
//   OUT/K/.zarray                 level K: shape [z, y, x], chunks [64, 64, 64], C order,
//                                 little endian, fill value 0, dimension_separator "/"
//   OUT/K/.zattrs                 {"volvis": {"chunk_min": [...], "chunk_max": [...]}}: the
//                                 range of the voxels of every chunk, in chunk order (x
//                                 fastest), null for a float chunk with no finite voxel
//   OUT/K/CZ/CY/CX                the chunks
// Level K+1 is level K averaged over 2x2x2 blocks (fewer at odd edges), rounded for
// integers, until a level fits in one chunk.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volvis/io/volume_io.h"
#include "volvis/io/zarr_codec.h"

namespace volvis::io {

// One Zarr array of a store: a pyramid level, or a plain array.
struct ZarrLevel {
    std::string folder;  // the folder holding .zarray
    Vec3i dims;          // voxels along x, y, z
    Vec3i chunk_shape;   // voxels of a chunk along x, y, z
    Vec3i chunk_counts;  // chunks along x, y, z (edge chunks overhang the volume)
    Vec3f spacing;       // from the multiscales scale of this level, else 1 x 1 x 1
    // The position of voxel (0, 0, 0), from the multiscales translations of this level
    // (after its scales, as OME-NGFF 0.4 composes them); nullopt where there are none.
    std::optional<Vec3d> origin;
    VoxelType type;
    ByteOrder byte_order;  // of the chunks' voxels
    ZarrCodec codec;
    double fill_value = 0;  // of missing chunks
    char separator = '.';   // between the indices of a chunk's key
    // Axes of the array: 3 (z, y, x), 2 (y, x: one slice) or up to 5, those before z of
    // size 1 (OME-Zarr's t and c).
    int axes = 3;
    // Per chunk, in chunk order (x fastest), from the "volvis" key of the array's .zattrs;
    // empty when it has none. Chunks with no finite voxel have no range.
    std::vector<std::optional<ValueRange>> chunk_ranges;

    std::uint64_t chunk_voxels() const {
        return std::uint64_t(chunk_shape.x) * chunk_shape.y * chunk_shape.z;
    }
    std::uint64_t chunk_bytes() const { return chunk_voxels() * voxel_size(type); }
    std::size_t chunk_number(Vec3i chunk) const {
        return std::size_t(chunk.x) +
               std::size_t(chunk_counts.x) *
                   (chunk.y + std::size_t(chunk_counts.y) * chunk.z);
    }
};

class ZarrStore {
  public:
    // Opens an OME-Zarr group (every level of its first multiscale), one of its levels
    // (STORE/K: that level alone, with the group's scale for it) or a plain Zarr v2 array,
    // reading only metadata. Throws Error naming the file for anything malformed or not
    // read: dtypes other than u1, u2, i2 and f4, order F, filters, other compressors, more
    // than three axes of size above 1, chunks larger than options.max_memory. Appends the
    // metadata files it reads to `files` unless that is null.
    static ZarrStore open(const std::string& path, const ReadOptions& options = {},
                          FileList* files = nullptr);

    int levels() const { return int(levels_.size()); }
    const ZarrLevel& level(int k) const { return levels_.at(std::size_t(k)); }

    // Reads chunk `chunk` (its indices along x, y, z) of level `level` into `out`, which
    // holds exactly level(level).chunk_bytes() bytes, as full-size chunk (edge chunks too)
    // in C order, x fastest, in the machine's byte order. A missing chunk file reads as
    // the fill value. Appends the chunk file read to `files` unless that is null.
    void read_chunk(int level, Vec3i chunk, std::span<std::byte> out,
                    FileList* files = nullptr) const;
    // The path of a chunk's file, whether or not it exists.
    std::string chunk_path(int level, Vec3i chunk) const;
    // The range of a chunk's voxels as the store records it (see above): nullopt where the
    // store records none, or the chunk has no finite voxel.
    std::optional<ValueRange> chunk_range(int level, Vec3i chunk) const;

  private:
    std::vector<ZarrLevel> levels_;
};

// The orientation of a level: its origin along the space's x, y and z axes, in a frame
// without patient axes; nullopt for a level without translations.
std::optional<Orientation> orientation_of(const ZarrLevel& level);

// Table entries (formats.cpp). A folder holding .zarray or .zgroup.
bool sniff_zarr_folder(const std::string& folder);
// Level 0 of a group, or the level or array the path names (see ZarrStore::open).
Volume read_ome_zarr(const std::string& path, const ReadOptions& options,
                     FileList* files = nullptr);
// Writes the store described above with the chunk compression options.compression names
// ("none", "zlib", "blosc"; empty: blosc with lz4), into a temporary folder beside `path`
// that is renamed to `path` once complete. Throws Error if `path` exists.
void write_ome_zarr(const Volume& volume, const std::string& path,
                    const WriteOptions& options);
FileList ome_zarr_output_files(const std::string& path, const WriteOptions& options);

// The names options.compression takes, and the codec of one; throws Error naming `path`
// otherwise.
inline constexpr std::string_view kZarrCompressions = "none, zlib, blosc";
ZarrCodec zarr_codec_named(std::string_view name, const std::string& path);

// Level k+1 of the pyramid from level k: each voxel the mean of a 2x2x2 block (of the
// voxels there are where a dimension is odd), rounded to the nearest integer, halves away
// from zero, for integer types. Dimensions become (d + 1) / 2.
Volume downsample_2x(const Volume& volume);

}  // namespace volvis::io
