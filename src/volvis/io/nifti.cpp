#include "volvis/io/nifti.h"

#include <nifti2_io.h>
#include <znzlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <type_traits>
#include <vector>

#include "volvis/io/rescale.h"
#include "volvis/io/voxel_conversion.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"
#include "volvis/util/progress.h"

namespace volvis::io {

namespace {

struct ImageFree {
    void operator()(nifti_image* image) const { nifti_image_free(image); }
};
using NiftiImage = std::unique_ptr<nifti_image, ImageFree>;

std::int32_t int32_at(std::span<const std::byte> head, std::size_t at, bool swap) {
    std::int32_t v;
    std::memcpy(&v, head.data() + at, sizeof v);
    return swap ? std::int32_t(__builtin_bswap32(std::uint32_t(v))) : v;
}

bool header_size_is(std::span<const std::byte> head, std::int32_t size) {
    return head.size() >= 4 &&
           (int32_at(head, 0, false) == size || int32_at(head, 0, true) == size);
}

bool magic_at(std::span<const std::byte> head, std::size_t at, const char* a,
              const char* b) {
    return head.size() >= at + 4 && (std::memcmp(head.data() + at, a, 4) == 0 ||
                                     std::memcmp(head.data() + at, b, 4) == 0);
}

// The stored type of a real-valued datatype; nullopt for the others.
std::optional<StoredType> stored_type(int datatype) {
    switch (datatype) {
        case DT_UINT8:
            return StoredType::UInt8;
        case DT_INT8:
            return StoredType::Int8;
        case DT_INT16:
            return StoredType::Int16;
        case DT_UINT16:
            return StoredType::UInt16;
        case DT_INT32:
            return StoredType::Int32;
        case DT_UINT32:
            return StoredType::UInt32;
        case DT_INT64:
            return StoredType::Int64;
        case DT_UINT64:
            return StoredType::UInt64;
        case DT_FLOAT32:
            return StoredType::Float32;
        case DT_FLOAT64:
            return StoredType::Float64;
        default:
            return std::nullopt;
    }
}

StoredType checked_stored_type(const std::string& path, int datatype) {
    std::optional<StoredType> stored = stored_type(datatype);
    if (!stored)
        throw Error(path, str_cat("unsupported voxel type ",
                                  nifti_datatype_string(datatype), " (NIfTI datatype ",
                                  datatype, "); only real scalars are read"));
    return *stored;
}

// scl_slope 0 means "no scaling", as does the identity.
Rescale scaling_of(const nifti_image& image) {
    if (image.scl_slope == 0.0 || !std::isfinite(image.scl_slope) ||
        !std::isfinite(image.scl_inter))
        return {};
    return {image.scl_slope, image.scl_inter};
}

[[noreturn]] void throw_truncated(const std::string& path, std::uint64_t bytes) {
    throw Error(
        path, str_cat("truncated or unreadable voxel data (", bytes, " bytes expected)"));
}

// Whether the image file holds its voxels uncompressed, to be read in place.
bool stored_uncompressed(const nifti_image& image) {
    return image.iname && !nifti_is_gzfile(image.iname);
}

ByteOrder file_order(const nifti_image& image) {
    constexpr int kMsbFirst = 2;  // MSB_FIRST, which nifti2_io.h #undefs at its end
    return image.byteorder == kMsbFirst ? ByteOrder::Big : ByteOrder::Little;
}

// Throws unless the uncompressed image file holds the first volume's `bytes`.
void check_image_size(const std::string& path, const nifti_image& image,
                      std::uint64_t bytes) {
    std::uint64_t size = file_size(image.iname);
    if (image.iname_offset < 0 || size < std::uint64_t(image.iname_offset) ||
        size - std::uint64_t(image.iname_offset) < bytes)
        throw_truncated(path, bytes);
}

// A length in the header's xyz_units in millimetres (unknown units are taken as mm).
double in_millimetres(double length, int units) {
    if (units == NIFTI_UNITS_METER) return length * 1000.0;
    if (units == NIFTI_UNITS_MICRON) return length / 1000.0;
    return length;
}

float millimetres(double spacing, int units) {
    if (!std::isfinite(spacing) || spacing == 0.0) return 1.f;  // unset in many files
    return float(in_millimetres(std::abs(spacing), units));
}

// The sform if sform_code is set, else the qform if qform_code is, as the NIfTI-1
// standard orders them (method 3, then 2), from RAS to LPS; nullopt for neither (method
// 1, the Analyze layout, which places the voxels nowhere).
std::optional<Orientation> orientation_of(const nifti_image& image) {
    const nifti_dmat44* affine = image.sform_code > 0   ? &image.sto_xyz
                                 : image.qform_code > 0 ? &image.qto_xyz
                                                        : nullptr;
    if (!affine) return std::nullopt;
    Orientation orientation;
    for (int a = 0; a < 3; ++a) {
        Vec3d column(affine->m[0][a], affine->m[1][a], affine->m[2][a]);
        double norm = length(column);
        if (!std::isfinite(norm) || norm == 0.0) return std::nullopt;
        orientation.axes[std::size_t(a)] = flip_lps_ras(column * (1.0 / norm));
    }
    Vec3d origin(affine->m[0][3], affine->m[1][3], affine->m[2][3]);
    if (!std::isfinite(length(origin))) return std::nullopt;
    orientation.origin = flip_lps_ras(origin * in_millimetres(1.0, image.xyz_units));
    return orientation;
}

struct ZnzClose {
    void operator()(znzptr* file) const { znzclose(file); }
};

// The stored values of the first volume, in the machine's byte order, handed over a
// chunk at a time from the image file, plain or gzip-compressed (through the NIfTI
// library's znzlib), so that no copy of the whole volume is ever held.
template <typename T>
class StoredValues {
  public:
    StoredValues(const std::string& path, const nifti_image& image, std::uint64_t count)
        : path_(path), image_(image), count_(count) {
        if (stored_uncompressed(image)) check_image_size(path, image, count * sizeof(T));
        file_.reset(znzopen(image.iname, "rb", nifti_is_gzfile(image.iname)));
        if (!file_) throw Error(image.iname, "cannot open");
    }

    // Calls f(values, index of the first value) for every chunk, in order.
    template <typename F>
    void for_each_chunk(Progress& progress, F&& f) {
        if (znzseek(file_.get(), image_.iname_offset, SEEK_SET) < 0)
            throw_truncated(path_, count_ * sizeof(T));
        std::vector<T> chunk(kVoxelChunkBytes / sizeof(T));
        for (std::uint64_t first = 0; first < count_;) {
            std::size_t n =
                std::size_t(std::min<std::uint64_t>(chunk.size(), count_ - first));
            if (znzread(chunk.data(), sizeof(T), n, file_.get()) != n)
                throw_truncated(path_, count_ * sizeof(T));
            to_native_order(std::as_writable_bytes(std::span(chunk.data(), n)), sizeof(T),
                            file_order(image_));
            f(std::span<const T>(chunk.data(), n), std::size_t(first));
            progress.advance(n * sizeof(T));
            first += n;
        }
    }

  private:
    const std::string& path_;
    const nifti_image& image_;
    std::uint64_t count_;
    std::unique_ptr<znzptr, ZnzClose> file_;
};

void note_extra_volumes(const std::string& path, const nifti_image& image,
                        std::int64_t volumes) {
    if (volumes > 1)
        std::fprintf(stderr,
                     "note: %s holds %lld volumes (%lld-D); reading the first (FSL's "
                     "`fslroi IN OUT N 1` extracts volume N, from 0)\n",
                     path.c_str(), static_cast<long long>(volumes),
                     static_cast<long long>(image.ndim));
}

}  // namespace

bool sniff_nifti(std::span<const std::byte> head, std::uint64_t) {
    return (header_size_is(head, 348) && magic_at(head, 344, "n+1", "ni1")) ||
           (header_size_is(head, 540) && magic_at(head, 4, "n+2", "ni2"));
}

Volume read_nifti(const std::string& path, const ReadOptions& options, FileList* files) {
    note_read(files, path);
    file_size(path);           // a clear message for a missing file
    nifti_set_debug_level(0);  // the library would print its own errors
    NiftiImage image(nifti_image_read(path.c_str(), 0));
    if (!image)
        throw Error(path,
                    "not a valid NIfTI or Analyze header (or its image file is missing)");
    // The other file of a pair, which the library found: the .img of a .hdr, or the
    // other way round.
    for (const char* name : {image->fname, image->iname})
        if (name && name != path) note_read(files, name);
    const StoredType stored = checked_stored_type(path, image->datatype);
    std::int64_t nx = image->nx, ny = std::max<std::int64_t>(image->ny, 1),
                 nz = std::max<std::int64_t>(image->nz, 1);
    std::uint64_t voxels = checked_volume_bytes(path, nx, ny, nz, VoxelType::UInt8);
    note_extra_volumes(path, *image, image->nvox / std::int64_t(voxels));
    std::uint64_t bytes = voxels * std::uint64_t(image->nbyper);

    Rescale scaling = scaling_of(*image);
    check_memory_budget(path, bytes, options);
    Volume volume;
    VoxelType type = converted_type(stored);
    if (stored == stored_type_of(type) && scaling.identity() &&
        stored_uncompressed(*image)) {
        // The common case: the file's voxels are the volume's, read straight into it.
        volume = allocate_volume(path, nx, ny, nz, type, options);
        check_image_size(path, *image, bytes);
        std::ifstream file(image->iname, std::ios::binary);
        if (!file) throw Error(image->iname, "cannot open");
        file.seekg(std::streamoff(image->iname_offset));
        read_voxels(file, path, volume, file_order(*image));
    } else {
        visit_stored_type(stored, [&](auto zero) {
            using T = decltype(zero);
            StoredValues<T> values(path, *image, voxels);
            // Rescaled values need their bounds first, for the type that holds them:
            // then the stored values are gone through twice.
            const int passes = scaling.identity() ? 1 : 2;
            Progress progress("reading", std::uint64_t(passes) * bytes);
            if (!scaling.identity()) {
                double lo = HUGE_VAL, hi = -HUGE_VAL;
                values.for_each_chunk(
                    progress, [&](std::span<const T> chunk, std::size_t) {
                        auto [min, max] = std::minmax_element(chunk.begin(), chunk.end());
                        lo = std::min(lo, double(*min));
                        hi = std::max(hi, double(*max));
                    });
                double a = scaling(lo), b = scaling(hi);
                type = rescaled_type(std::min(a, b), std::max(a, b),
                                     std::is_integral_v<T> && scaling.integral());
            }
            volume = allocate_volume(path, nx, ny, nz, type, options);
            if (scaling.identity()) {
                VoxelConverter converter(volume, stored);
                values.for_each_chunk(progress,
                                      [&](std::span<const T> chunk, std::size_t first) {
                                          converter.convert(std::as_bytes(chunk), first);
                                      });
                converter.finish(path);
                return;
            }
            ValueRangeAccumulator range;
            values.for_each_chunk(
                progress, [&](std::span<const T> chunk, std::size_t first) {
                    copy_rescaled(chunk, scaling, volume, first);
                    range.add(volume.bytes().subspan(first * voxel_size(type),
                                                     chunk.size() * voxel_size(type)),
                              type);
                });
            volume.set_range(range);
        });
    }
    volume.set_spacing({millimetres(image->dx, image->xyz_units),
                        millimetres(image->dy, image->xyz_units),
                        millimetres(image->dz, image->xyz_units)});
    volume.set_orientation(orientation_of(*image));
    return volume;
}

}  // namespace volvis::io
