#include "volvis/io/raw_source.h"

#include <filesystem>

#include "volvis/io/fld.h"
#include "volvis/io/metaimage.h"
#include "volvis/io/nrrd.h"
#include "volvis/io/raw.h"
#include "volvis/io/slice_stack.h"
#include "volvis/io/tuwien_dat.h"
#include "volvis/io/voreen_dat.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

RawSource slice_stack_source(const std::string& path, const ReadOptions& options) {
    if (!options.raw)
        throw Error(path,
                    "a slice stack has no header: give its layout with --raw-dims and "
                    "--raw-type");
    RawSource source{{}, *options.raw};
    RawLayout& layout = source.layout;
    std::vector<std::filesystem::path> files = find_slices(path);
    if (std::uint64_t(layout.dims.z) > files.size())
        throw Error(path, str_cat("stack has ", files.size(), " slices, fewer than the ",
                                  layout.dims.z, " asked for"));
    if (layout.dims.z > 0) files.resize(std::size_t(layout.dims.z));
    layout.dims.z = int(files.size());
    for (const std::filesystem::path& file : files) {
        expect_voxel_bytes(file.string(), file_size(file.string()), layout.header_bytes,
                           layout.dims.x, layout.dims.y, 1, layout.type);
        source.files.push_back(file.string());
    }
    return source;
}

}  // namespace

std::optional<RawSource> raw_source(const std::string& path, const ReadOptions& options) {
    if (path.starts_with("builtin:")) return std::nullopt;  // made, not read
    // Voxels that are converted as they are read are not where the layout says.
    if (options.raw && options.raw->stored) return std::nullopt;
    if (options.slice_stack) return slice_stack_source(path, options);
    if (options.raw) {
        const RawLayout& layout = *options.raw;
        expect_voxel_bytes(path, file_size(path), layout.header_bytes, layout.dims.x,
                           layout.dims.y, layout.dims.z, layout.type);
        return RawSource{{path}, layout};
    }
    if (std::filesystem::is_directory(path)) return std::nullopt;
    const VolumeFormat& format = format_of(path);
    if (format.read == read_tuwien_dat) return locate_tuwien_dat(path, options);
    if (format.read == read_voreen_dat) return locate_voreen_dat(path, options);
    if (format.read == read_nrrd) return locate_nrrd(path, options);
    if (format.read == read_metaimage) return locate_metaimage(path, options);
    if (format.read == read_fld) return locate_fld(path, options);
    return std::nullopt;
}

}  // namespace volvis::io
