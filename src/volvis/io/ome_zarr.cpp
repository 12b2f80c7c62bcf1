#include "volvis/io/ome_zarr.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "volvis/io/header_fields.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"
#include "volvis/util/thread_pool.h"

namespace volvis::io {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Metadata files larger than this are refused before reading: the chunk ranges of a
// 4096^3 level take a few MiB.
constexpr std::uint64_t kMaxMetadataBytes = std::uint64_t(256) << 20;

bool path_exists(const fs::path& path) {
    std::error_code ec;
    return fs::exists(path, ec);
}

json read_json(const std::string& path, FileList* files) {
    const std::string text = read_small_text_file(path, kMaxMetadataBytes, "metadata");
    note_read(files, path);
    json value = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (value.is_discarded()) throw Error(path, "malformed JSON");
    if (!value.is_object()) throw Error(path, "is not a JSON object");
    return value;
}

// A JSON value quoted for a message: strings without their JSON quotes.
std::string shown(const json& value) {
    return quoted_excerpt(value.is_string() ? value.get<std::string>() : value.dump());
}

// A JSON number that a float holds (finite, within the float range), or nullopt.
std::optional<float> finite_float(const json& value) {
    if (!value.is_number()) return std::nullopt;
    double v = value.get<double>();
    if (!std::isfinite(v) || std::abs(v) > std::numeric_limits<float>::max())
        return std::nullopt;
    return float(v);
}

void check_zarr_format(const json& metadata, const std::string& path) {
    auto it = metadata.find("zarr_format");
    if (it == metadata.end()) throw Error(path, "has no \"zarr_format\"");
    if (*it != 2)
        throw Error(path, str_cat("zarr_format ", shown(*it), " is not read (read: 2)"));
}

// A list of positive integers that fit an int, as "shape" and "chunks" are.
std::vector<int> positive_ints(const json& metadata, const char* key,
                               const std::string& path) {
    auto it = metadata.find(key);
    if (it == metadata.end() || !it->is_array())
        throw Error(path, str_cat("\"", key, "\" is missing or not a list"));
    std::vector<int> values;
    for (const json& v : *it) {
        if (!v.is_number_integer() || v.get<std::int64_t>() <= 0 ||
            v.get<std::int64_t>() > std::numeric_limits<int>::max())
            throw Error(path, str_cat("\"", key, "\" holds ", shown(v),
                                      ", not a positive integer below 2^31"));
        values.push_back(v.get<int>());
    }
    return values;
}

// dtype "<u2": the byte order ('<', '>', or '|' for one byte) and the type.
void parse_dtype(const json& metadata, const std::string& path, ZarrLevel& level) {
    auto it = metadata.find("dtype");
    if (it == metadata.end()) throw Error(path, "has no \"dtype\"");
    std::string dtype = it->is_string() ? it->get<std::string>() : "";
    static const struct {
        std::string_view code;
        VoxelType type;
    } kTypes[] = {{"u1", VoxelType::UInt8},
                  {"u2", VoxelType::UInt16},
                  {"i2", VoxelType::Int16},
                  {"f4", VoxelType::Float32}};
    if (it->is_string() && dtype.size() == 3 && std::strchr("<>|", dtype[0])) {
        for (const auto& known : kTypes) {
            if (dtype.substr(1) != known.code) continue;
            if (dtype[0] == '|' && voxel_size(known.type) != 1) break;
            level.type = known.type;
            level.byte_order = dtype[0] == '>' ? ByteOrder::Big : ByteOrder::Little;
            return;
        }
    }
    throw Error(path, str_cat("dtype ", shown(*it),
                              " is not read (read: |u1, <u2, >u2, <i2, >i2, <f4, >f4)"));
}

double parse_fill_value(const json& value, const std::string& path, VoxelType type) {
    if (value.is_null()) return 0;  // no fill value: zarr reads missing chunks as zeros
    bool is_float = type == VoxelType::Float32;
    if (is_float && value.is_string()) {
        std::string name = value.get<std::string>();
        if (name == "NaN") return std::numeric_limits<double>::quiet_NaN();
        if (name == "Infinity") return std::numeric_limits<double>::infinity();
        if (name == "-Infinity") return -std::numeric_limits<double>::infinity();
    }
    if (value.is_number()) {
        double fill = value.get<double>();
        if (is_float && finite_float(value)) return fill;
        double lowest = visit_voxel_type(type, [](auto t) {
            return double(std::numeric_limits<decltype(t)>::lowest());
        });
        double highest = visit_voxel_type(
            type, [](auto t) { return double(std::numeric_limits<decltype(t)>::max()); });
        if (!is_float && fill == std::floor(fill) && fill >= lowest && fill <= highest)
            return fill;
    }
    throw Error(path,
                str_cat("fill_value ", shown(value), " does not fit ", to_string(type)));
}

// The chunk ranges of the "volvis" key of an array's .zattrs (see ome_zarr.h).
void parse_chunk_ranges(const json& attributes, const std::string& path,
                        ZarrLevel& level) {
    auto volvis = attributes.find("volvis");
    if (volvis == attributes.end()) return;
    std::uint64_t chunks = std::uint64_t(level.chunk_counts.x) * level.chunk_counts.y *
                           std::uint64_t(level.chunk_counts.z);
    auto list = [&](const char* key) -> const json& {
        if (!volvis->is_object() || !volvis->contains(key) ||
            !(*volvis)[key].is_array() || (*volvis)[key].size() != chunks)
            throw Error(path, str_cat("\"volvis\".\"", key, "\" is not a list of ",
                                      chunks, " values, one per chunk"));
        return (*volvis)[key];
    };
    const json& minima = list("chunk_min");
    const json& maxima = list("chunk_max");
    level.chunk_ranges.resize(chunks);
    for (std::size_t i = 0; i < chunks; ++i) {
        if (minima[i].is_null() && maxima[i].is_null()) continue;
        std::optional<float> min = finite_float(minima[i]), max = finite_float(maxima[i]);
        if (!min || !max || *min > *max)
            throw Error(path, str_cat("\"volvis\" range of chunk ", i,
                                      " is not a pair of finite numbers, min <= max"));
        level.chunk_ranges[i] = ValueRange{*min, *max};
    }
}

// Where the voxels of a level lie: voxel (i, j, k) at origin + (i, j, k) * spacing.
// `translated`: whether any transformation was a translation (else the store says
// nothing of where the volume lies, and it has no orientation).
struct Placement {
    Vec3f spacing{1.f, 1.f, 1.f};
    Vec3d origin{0.0, 0.0, 0.0};
    bool translated = false;
};

ZarrLevel open_array(const fs::path& folder, const Placement& placement,
                     const ReadOptions& options, FileList* files) {
    std::string path = (folder / ".zarray").string();
    json zarray = read_json(path, files);
    check_zarr_format(zarray, path);
    ZarrLevel level;
    level.folder = folder.string();
    level.spacing = placement.spacing;
    if (placement.translated) level.origin = placement.origin;
    parse_dtype(zarray, path, level);
    std::vector<int> shape = positive_ints(zarray, "shape", path);
    std::vector<int> chunks = positive_ints(zarray, "chunks", path);
    if (shape.size() < 2 || shape.size() > 5 || chunks.size() != shape.size())
        throw Error(path, str_cat("shape has ", shape.size(), " axes and chunks ",
                                  chunks.size(), "; read: the same number, 2 to 5"));
    level.axes = int(shape.size());
    for (int a = 0; a + 3 < level.axes; ++a)
        if (shape[std::size_t(a)] != 1 || chunks[std::size_t(a)] != 1)
            throw Error(path, str_cat("axis ", a, " has size ", shape[std::size_t(a)],
                                      " and chunk ", chunks[std::size_t(a)],
                                      "; only z, y, x may be larger than 1"));
    auto axis = [&](const std::vector<int>& v, int from_end) {
        return from_end < level.axes ? v[v.size() - 1 - std::size_t(from_end)] : 1;
    };
    level.dims = {axis(shape, 0), axis(shape, 1), axis(shape, 2)};
    level.chunk_shape = {axis(chunks, 0), axis(chunks, 1), axis(chunks, 2)};
    for (int i = 0; i < 3; ++i)
        level.chunk_counts[i] = (level.dims[i] - 1) / level.chunk_shape[i] + 1;
    check_memory_budget(
        path,
        checked_volume_bytes(path, level.chunk_shape.x, level.chunk_shape.y,
                             level.chunk_shape.z, level.type),
        options);

    if (auto order = zarray.find("order"); order == zarray.end() || *order != "C")
        throw Error(path,
                    str_cat("order ", order == zarray.end() ? "missing" : shown(*order),
                            " is not read (read: \"C\")"));
    if (auto filters = zarray.find("filters");
        filters != zarray.end() && !filters->is_null() && !filters->empty())
        throw Error(path, "filters are not read (read: null)");
    level.codec = parse_zarr_compressor(zarray.value("compressor", json()), path);
    level.fill_value =
        parse_fill_value(zarray.value("fill_value", json()), path, level.type);
    if (auto separator = zarray.find("dimension_separator"); separator != zarray.end()) {
        if (*separator != "." && *separator != "/")
            throw Error(path, str_cat("dimension_separator ", shown(*separator),
                                      " is neither \".\" nor \"/\""));
        level.separator = separator->get<std::string>()[0];
    }

    fs::path attributes = folder / ".zattrs";
    if (path_exists(attributes))
        parse_chunk_ranges(read_json(attributes.string(), files), attributes.string(),
                           level);
    return level;
}

// The last three entries (z, y, x of however many axes) of the list `key` of a
// transformation, as x, y, z; each a finite number.
Vec3d spatial_entries(const json& transformation, const char* key,
                      const std::string& path) {
    const json& values = transformation.value(key, json());
    if (!values.is_array() || values.size() < 2)
        throw Error(path,
                    str_cat("a \"", key, "\" transformation has no list of ", key, "s"));
    Vec3d result{0.0, 0.0, 0.0};
    for (std::size_t i = 0; i < std::min<std::size_t>(3, values.size()); ++i) {
        const json& v = values[values.size() - 1 - i];
        if (!v.is_number() || !std::isfinite(v.get<double>()))
            throw Error(path, str_cat(key, " ", shown(v), " is not a finite number"));
        result[int(i)] = v.get<double>();
    }
    return result;
}

// Applies the "scale" and "translation" transformations of a multiscale or one of its
// datasets, in their order, after what `placement` holds: OME-NGFF 0.4 lists a dataset's
// scale and then its translation, and applies the multiscale's after the dataset's.
void apply_transformations(const json& object, const std::string& path,
                           Placement& placement) {
    auto transforms = object.find("coordinateTransformations");
    if (transforms == object.end()) return;
    if (!transforms->is_array())
        throw Error(path, "\"coordinateTransformations\" is not a list");
    for (const json& t : *transforms) {
        if (!t.is_object()) continue;
        const json& type = t.value("type", json());
        if (type == "scale") {
            Vec3d scale = spatial_entries(t, "scale", path);
            for (int i = 0; i < 3; ++i) {
                if (!(scale[i] > 0))
                    throw Error(
                        path, str_cat("scale '", scale[i], "' is not a positive number"));
                placement.spacing[i] *= float(scale[i]);
                placement.origin[i] *= scale[i];
            }
        } else if (type == "translation") {
            placement.origin += spatial_entries(t, "translation", path);
            placement.translated = true;
        }
    }
}

struct Dataset {
    std::string path;
    Placement placement;
};

// The datasets of the first multiscale of a group's .zattrs, with their placement.
std::vector<Dataset> multiscale_datasets(const json& attributes,
                                         const std::string& path) {
    const json& multiscales = attributes.value("multiscales", json());
    if (!multiscales.is_array() || multiscales.empty() || !multiscales[0].is_object())
        throw Error(path, "has no \"multiscales\" (a group that is no OME-Zarr image)");
    const json& multiscale = multiscales[0];
    const json& datasets = multiscale.value("datasets", json());
    if (!datasets.is_array() || datasets.empty())
        throw Error(path, "multiscale has no \"datasets\"");
    std::vector<Dataset> result;
    for (const json& d : datasets) {
        const json& name = d.is_object() ? d.value("path", json()) : json();
        // A level is a folder inside the group: no absolute paths, no way out of it.
        fs::path relative =
            name.is_string() ? fs::path(name.get<std::string>()) : fs::path();
        if (relative.empty() || relative.is_absolute() ||
            std::ranges::find(relative, "..") != relative.end())
            throw Error(path, str_cat("dataset path ", shown(name),
                                      " is not a folder inside the group"));
        Placement placement;
        apply_transformations(d, path, placement);
        apply_transformations(multiscale, path, placement);
        for (int i = 0; i < 3; ++i)
            if (!(placement.spacing[i] > 0) || !std::isfinite(placement.spacing[i]))
                throw Error(path, str_cat("the scales of dataset ", shown(name),
                                          " multiply to a spacing out of range"));
        if (!std::isfinite(placement.origin.x) || !std::isfinite(placement.origin.y) ||
            !std::isfinite(placement.origin.z))
            throw Error(path, str_cat("the transformations of dataset ", shown(name),
                                      " place it out of range"));
        result.push_back({relative.string(), placement});
    }
    return result;
}

// `folder` without a trailing separator, so that its file name is its last component.
fs::path without_trailing_separator(const std::string& folder) {
    fs::path path = fs::path(folder).lexically_normal();
    return path.has_filename() ? path : path.parent_path();
}

}  // namespace

ZarrStore ZarrStore::open(const std::string& path, const ReadOptions& options,
                          FileList* files) {
    fs::path folder = without_trailing_separator(path);
    ZarrStore store;
    if (path_exists(folder / ".zarray")) {
        // A level of a group takes its placement from the group's multiscales.
        Placement placement;
        fs::path group = folder.parent_path();
        if (group.empty()) group = ".";
        if (path_exists(group / ".zgroup") && path_exists(group / ".zattrs")) {
            std::string attributes_path = (group / ".zattrs").string();
            json attributes = read_json(attributes_path, files);
            if (attributes.contains("multiscales"))
                for (const Dataset& d : multiscale_datasets(attributes, attributes_path))
                    if (fs::path(d.path) == folder.filename()) placement = d.placement;
        }
        store.levels_.push_back(open_array(folder, placement, options, files));
        return store;
    }
    if (!path_exists(folder / ".zgroup"))
        throw Error(path, "holds neither .zarray nor .zgroup: not a Zarr store");
    std::string zgroup = (folder / ".zgroup").string();
    check_zarr_format(read_json(zgroup, files), zgroup);
    std::string attributes_path = (folder / ".zattrs").string();
    if (!path_exists(attributes_path))
        throw Error(path,
                    "group has no .zattrs, so no multiscales (name an array in it)");
    json attributes = read_json(attributes_path, files);
    for (const Dataset& d : multiscale_datasets(attributes, attributes_path)) {
        fs::path level = folder / d.path;
        if (!path_exists(level / ".zarray"))
            throw Error(attributes_path,
                        str_cat("dataset ", quoted_excerpt(d.path), " has no .zarray"));
        store.levels_.push_back(open_array(level, d.placement, options, files));
    }
    return store;
}

std::string ZarrStore::chunk_path(int level_index, Vec3i chunk) const {
    const ZarrLevel& l = level(level_index);
    std::string key;
    for (int a = 0; a + 3 < l.axes; ++a) key += str_cat("0", l.separator);
    if (l.axes >= 3) key += str_cat(chunk.z, l.separator);
    key += str_cat(chunk.y, l.separator, chunk.x);
    return (fs::path(l.folder) / key).string();
}

void ZarrStore::read_chunk(int level_index, Vec3i chunk, std::span<std::byte> out,
                           FileList* files) const {
    const ZarrLevel& l = level(level_index);
    for (int i = 0; i < 3; ++i)
        if (chunk[i] < 0 || chunk[i] >= l.chunk_counts[i])
            throw Error(l.folder, str_cat("chunk ", chunk.x, ",", chunk.y, ",", chunk.z,
                                          " is outside the chunk grid"));
    if (out.size() != l.chunk_bytes())
        throw Error(l.folder,
                    str_cat("a chunk is ", l.chunk_bytes(), " bytes, not ", out.size()));
    std::string file = chunk_path(level_index, chunk);
    if (!path_exists(file)) {
        visit_voxel_type(l.type, [&](auto t) {
            using T = decltype(t);
            std::fill_n(reinterpret_cast<T*>(out.data()), l.chunk_voxels(),
                        T(l.fill_value));
        });
        return;
    }
    note_read(files, file);
    decode_zarr_chunk(file, l.codec, out);
    to_native_order(out, l.type, l.byte_order);
}

std::optional<ValueRange> ZarrStore::chunk_range(int level_index, Vec3i chunk) const {
    const ZarrLevel& l = level(level_index);
    if (l.chunk_ranges.empty()) return std::nullopt;
    return l.chunk_ranges.at(l.chunk_number(chunk));
}

std::optional<Orientation> orientation_of(const ZarrLevel& level) {
    if (!level.origin) return std::nullopt;
    Orientation orientation;
    orientation.origin = *level.origin;
    // OME-NGFF names its axes z, y and x in a microscope's or a simulation's space, not
    // a patient's: the position is kept, but there is no anatomical code or view (were
    // it taken for LPS, a sample would be labelled left, posterior and superior).
    orientation.patient = false;
    return orientation;
}

bool sniff_zarr_folder(const std::string& folder) {
    return path_exists(fs::path(folder) / ".zarray") ||
           path_exists(fs::path(folder) / ".zgroup");
}

Volume read_ome_zarr(const std::string& path, const ReadOptions& options,
                     FileList* files) {
    std::error_code ec;
    if (!fs::is_directory(path, ec))
        throw Error(path, "is not a folder (a Zarr store is one)");
    ZarrStore store = ZarrStore::open(path, options, files);
    const ZarrLevel& level = store.level(0);
    Volume volume = allocate_volume(path, level.dims.x, level.dims.y, level.dims.z,
                                    level.type, options);
    volume.set_spacing(level.spacing);
    volume.set_orientation(orientation_of(level));
    const std::size_t voxel_bytes = voxel_size(level.type);
    const Vec3i s = level.chunk_shape;
    const Vec3i counts = level.chunk_counts;

    // Rows of chunks along x are decoded in parallel, each thread with a chunk buffer of
    // its own: as many threads as the memory budget leaves buffers for, at least one.
    const std::int64_t rows = std::int64_t(counts.y) * counts.z;
    const std::uint64_t spare =
        options.max_memory -
        std::min<std::uint64_t>(options.max_memory, volume.byte_size());
    const int threads = int(std::clamp<std::uint64_t>(
        std::min<std::uint64_t>({std::uint64_t(rows),
                                 std::uint64_t(default_thread_count()),
                                 spare / level.chunk_bytes()}),
        1, std::uint64_t(default_thread_count())));
    // Per row, the chunk files read (appended to `files` in row order) and the first
    // error, so that a store with several bad chunks names the same one every time.
    std::vector<FileList> row_files(std::size_t(files ? rows : 0));
    std::mutex failure_mutex;
    std::int64_t failed_row = rows;
    std::exception_ptr failure;
    ThreadPool::shared().run(threads, [&](int thread) {
        std::vector<std::byte> chunk;
        for (std::int64_t row = thread; row < rows; row += threads) {
            try {
                chunk.resize(level.chunk_bytes());
                const int cy = int(row % counts.y), cz = int(row / counts.y);
                for (int cx = 0; cx < counts.x; ++cx) {
                    store.read_chunk(0, {cx, cy, cz}, chunk,
                                     files ? &row_files[std::size_t(row)] : nullptr);
                    // Edge chunks overhang the volume: copy the part inside.
                    Vec3i origin{cx * s.x, cy * s.y, cz * s.z};
                    int nx = std::min(s.x, level.dims.x - origin.x);
                    int ny = std::min(s.y, level.dims.y - origin.y);
                    int nz = std::min(s.z, level.dims.z - origin.z);
                    for (int z = 0; z < nz; ++z)
                        for (int y = 0; y < ny; ++y) {
                            std::size_t from =
                                (std::size_t(z) * s.y + y) * std::size_t(s.x);
                            std::memcpy(
                                volume.bytes().data() +
                                    volume.index(origin.x, origin.y + y, origin.z + z) *
                                        voxel_bytes,
                                chunk.data() + from * voxel_bytes,
                                std::size_t(nx) * voxel_bytes);
                        }
                }
            } catch (...) {
                std::lock_guard lock(failure_mutex);
                if (row < failed_row)
                    failed_row = row, failure = std::current_exception();
                return;
            }
        }
    });
    if (failure) std::rethrow_exception(failure);
    for (FileList& read : row_files)
        files->insert(files->end(), read.begin(), read.end());
    volume.update_range();
    return volume;
}

}  // namespace volvis::io
