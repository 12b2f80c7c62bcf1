#include "volvis/io/tiff.h"

#include <tiffio.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "volvis/io/voxel_conversion.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"
#include "volvis/util/progress.h"

namespace volvis::io {

namespace {

namespace fs = std::filesystem;

// An open TIFF whose libtiff errors are kept for the message of the Error thrown, rather
// than printed; warnings (unknown private tags, mostly) are dropped.
class TiffFile {
  public:
    explicit TiffFile(const std::string& path) : path_(path) {
        TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
        TIFFOpenOptionsSetErrorHandlerExtR(options, keep_error, &error_);
        TIFFOpenOptionsSetWarningHandlerExtR(options, ignore_warning, nullptr);
        tiff_ = TIFFOpenExt(path.c_str(), "r", options);
        TIFFOpenOptionsFree(options);
        if (!tiff_) fail("cannot open as TIFF");
    }
    ~TiffFile() { TIFFClose(tiff_); }
    TiffFile(const TiffFile&) = delete;
    TiffFile& operator=(const TiffFile&) = delete;

    TIFF* get() const { return tiff_; }
    const std::string& path() const { return path_; }

    // Throws Error "path: problem (what libtiff said)".
    [[noreturn]] void fail(const std::string& problem) const {
        throw Error(path_,
                    error_.empty() ? problem : str_cat(problem, " (", error_, ")"));
    }

  private:
    static int keep_error(TIFF*, void* error, const char*, const char* format,
                          va_list args) {
        char message[256];
        std::vsnprintf(message, sizeof message, format, args);
        *static_cast<std::string*>(error) = message;
        return 1;
    }
    static int ignore_warning(TIFF*, void*, const char*, const char*, va_list) {
        return 1;
    }

    std::string path_, error_;
    TIFF* tiff_ = nullptr;
};

struct PageLayout {
    std::uint32_t width = 0, height = 0;
    StoredType type = StoredType::UInt8;

    bool operator==(const PageLayout&) const = default;
};

std::string describe(const PageLayout& layout) {
    return str_cat(layout.width, " x ", layout.height, " ", to_string(layout.type));
}

StoredType page_stored_type(const TiffFile& file, std::uint16_t bits,
                            std::uint16_t format) {
    constexpr StoredType kUnsigned[] = {StoredType::UInt8, StoredType::UInt16,
                                        StoredType::UInt32, StoredType::UInt64};
    constexpr StoredType kSigned[] = {StoredType::Int8, StoredType::Int16,
                                      StoredType::Int32, StoredType::Int64};
    const int size_index = bits == 8    ? 0
                           : bits == 16 ? 1
                           : bits == 32 ? 2
                           : bits == 64 ? 3
                                        : -1;
    if (size_index >= 0 && format == SAMPLEFORMAT_UINT) return kUnsigned[size_index];
    if (size_index >= 0 && format == SAMPLEFORMAT_INT) return kSigned[size_index];
    if (bits == 32 && format == SAMPLEFORMAT_IEEEFP) return StoredType::Float32;
    if (bits == 64 && format == SAMPLEFORMAT_IEEEFP) return StoredType::Float64;
    const char* kind = format == SAMPLEFORMAT_INT      ? "signed"
                       : format == SAMPLEFORMAT_IEEEFP ? "float"
                                                       : "unsigned";
    file.fail(str_cat("unsupported samples: ", bits, "-bit ", kind,
                      " (8 to 64-bit integers and 32 or 64-bit floats are read)"));
}

// The layout of the current page; throws Error for pages that are not greyscale.
PageLayout page_layout(const TiffFile& file) {
    TIFF* tiff = file.get();
    PageLayout layout;
    std::uint16_t samples = 1, bits = 1, format = SAMPLEFORMAT_UINT;
    std::uint16_t photometric = PHOTOMETRIC_MINISBLACK;
    if (!TIFFGetField(tiff, TIFFTAG_IMAGEWIDTH, &layout.width) ||
        !TIFFGetField(tiff, TIFFTAG_IMAGELENGTH, &layout.height))
        file.fail("page has no image width or length");
    TIFFGetFieldDefaulted(tiff, TIFFTAG_SAMPLESPERPIXEL, &samples);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_BITSPERSAMPLE, &bits);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_SAMPLEFORMAT, &format);
    TIFFGetField(tiff, TIFFTAG_PHOTOMETRIC, &photometric);
    if (samples != 1 || photometric != PHOTOMETRIC_MINISBLACK)
        file.fail(str_cat("unsupported: ", samples, " samples per pixel, photometric ",
                          photometric, " (only greyscale with black at 0 is read)"));
    layout.type = page_stored_type(file, bits, format);
    return layout;
}

// Reads the current page, striped or tiled, into `out` (one page of voxels).
void read_page(const TiffFile& file, const PageLayout& layout, std::byte* out) {
    TIFF* tiff = file.get();
    const std::size_t pixel = stored_size(layout.type), row = layout.width * pixel;
    if (!TIFFIsTiled(tiff)) {
        std::uint32_t rows_per_strip = layout.height;
        TIFFGetFieldDefaulted(tiff, TIFFTAG_ROWSPERSTRIP, &rows_per_strip);
        rows_per_strip = std::min(rows_per_strip, layout.height);
        for (std::uint32_t y = 0; y < layout.height; y += rows_per_strip) {
            std::uint32_t rows = std::min(rows_per_strip, layout.height - y);
            auto bytes = tmsize_t(rows * row);
            if (TIFFReadEncodedStrip(tiff, TIFFComputeStrip(tiff, y, 0), out + y * row,
                                     bytes) != bytes)
                file.fail(str_cat("truncated or damaged image data at row ", y));
        }
        return;
    }
    std::uint32_t tile_width = 0, tile_height = 0;
    TIFFGetField(tiff, TIFFTAG_TILEWIDTH, &tile_width);
    TIFFGetField(tiff, TIFFTAG_TILELENGTH, &tile_height);
    std::vector<std::byte> tile(std::size_t(TIFFTileSize(tiff)));
    if (tile_width == 0 || tile_height == 0 ||
        tile.size() < tile_width * tile_height * pixel)
        file.fail("inconsistent tile size");
    for (std::uint32_t y = 0; y < layout.height; y += tile_height) {
        for (std::uint32_t x = 0; x < layout.width; x += tile_width) {
            if (TIFFReadTile(tiff, tile.data(), x, y, 0, 0) < 0)
                file.fail(str_cat("truncated or damaged tile at ", x, ", ", y));
            // Tiles at the right and bottom edges reach past the image.
            std::size_t width = std::min(tile_width, layout.width - x) * pixel;
            for (std::uint32_t r = 0; r < tile_height && y + r < layout.height; ++r)
                std::memcpy(out + (y + r) * row + x * pixel,
                            tile.data() + r * tile_width * pixel, width);
        }
    }
}

// Reads pages into the consecutive slices of a volume of converted_type(stored): straight
// into the slice where the volume has the stored type, else through a VoxelConverter.
class SliceWriter {
  public:
    SliceWriter(Volume& volume, StoredType stored)
        : volume_(volume), progress_("reading", volume.byte_size()) {
        if (stored != stored_type_of(volume.type())) {
            converter_.emplace(volume, stored);
            page_.resize(slice_voxels() * stored_size(stored));
        }
    }

    void read(const TiffFile& file, const PageLayout& layout, int z) {
        const std::size_t bytes = slice_voxels() * voxel_size(volume_.type());
        std::span<std::byte> slice =
            volume_.bytes().subspan(std::size_t(z) * bytes, bytes);
        if (converter_) {
            read_page(file, layout, page_.data());
            converter_->convert(page_, std::size_t(z) * slice_voxels());
        } else {
            read_page(file, layout, slice.data());
            range_.add(slice, volume_.type());  // while it is in cache
        }
        progress_.advance(slice.size());
    }

    void finish(const std::string& path) {
        if (converter_) return converter_->finish(path);
        volume_.set_range(range_);
    }

  private:
    std::size_t slice_voxels() const {
        return std::size_t(volume_.dims().x) * volume_.dims().y;
    }

    Volume& volume_;
    Progress progress_;
    ValueRangeAccumulator range_;
    std::optional<VoxelConverter> converter_;
    std::vector<std::byte> page_;  // one page of stored values, for the converter
};

// The current page's text tag `tag`, empty if it has none.
std::string text_tag(const TiffFile& file, ttag_t tag) {
    const char* text = nullptr;
    if (!TIFFGetField(file.get(), tag, &text) || !text) return {};
    return text;
}

// The "key=value" lines of an ImageJ ImageDescription ("ImageJ=1.11a\nimages=24\n...").
std::map<std::string, std::string, std::less<>> imagej_fields(std::string_view text) {
    std::map<std::string, std::string, std::less<>> fields;
    while (!text.empty()) {
        std::string_view line = text.substr(0, text.find('\n'));
        text.remove_prefix(std::min(text.size(), line.size() + 1));
        std::size_t equals = line.find('=');
        if (equals != line.npos)
            fields.emplace(line.substr(0, equals), line.substr(equals + 1));
    }
    return fields;
}

// A length in `unit` (ImageJ's unit=, OME's PhysicalSizeXUnit) in millimetres, VolVis's
// unit; unknown units (ImageJ's "pixel", say) leave the number as it is.
double millimetres(double length, std::string_view unit) {
    if (unit == "nm") return length * 1e-6;
    // ImageJ writes the micro sign as the text "\\u00B5".
    if (unit == "micron" || unit == "um" || unit == "\u00b5m" || unit == "\u03bcm" ||
        unit == "\\u00B5m")
        return length * 1e-3;
    if (unit == "cm") return length * 10.0;
    if (unit == "m") return length * 1e3;
    if (unit == "inch" || unit == "in") return length * 25.4;
    return length;
}

// A positive finite number, or nullopt.
std::optional<double> positive_number(std::string_view text) {
    double value = 0.0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end == text.data() || !std::isfinite(value) || value <= 0)
        return std::nullopt;
    return value;
}

// What the ImageJ or OME-XML ImageDescription of the first page says of the stack.
// Hyperstacks interleave channels and time points with the slices: the page of channel
// c, slice z and time point t (from 0) is c * channel_step + z * slice_step + t *
// time_step.
struct StackDescription {
    Vec3f spacing{1.f, 1.f, 1.f};
    const char* writer = nullptr;  // "ImageJ" or "OME-TIFF"; null for other files
    std::int64_t channels = 1, slices = 0, times = 1;  // slices 0: every page
    std::int64_t channel_step = 1, slice_step = 1, time_step = 1;
};

// The value of attribute `name` of the first <Pixels> element of an OME-XML text.
std::optional<std::string_view> ome_pixels_attribute(std::string_view xml,
                                                     std::string_view name) {
    std::size_t pixels = xml.find("<Pixels ");
    if (pixels == xml.npos) pixels = xml.find(":Pixels ");
    if (pixels == xml.npos) return std::nullopt;
    std::string_view element = xml.substr(pixels, xml.find('>', pixels) - pixels);
    for (std::size_t at = 0; (at = element.find(name, at)) != element.npos; ++at) {
        if (element[at - 1] != ' ' && element[at - 1] != '\n') continue;
        std::size_t quote = at + name.size();
        if (element.substr(quote, 2) != "=\"") continue;
        std::size_t end = element.find('"', quote + 2);
        if (end == element.npos) return std::nullopt;
        return element.substr(quote + 2, end - quote - 2);
    }
    return std::nullopt;
}

StackDescription describe_stack(const TiffFile& file) {
    StackDescription stack;
    std::string text = text_tag(file, TIFFTAG_IMAGEDESCRIPTION);
    if (text.starts_with("ImageJ=")) {
        auto fields = imagej_fields(text);
        auto count = [&](const char* key) -> std::int64_t {
            auto it = fields.find(key);
            std::optional<double> n =
                it == fields.end() ? std::nullopt : positive_number(it->second);
            return n ? std::int64_t(*n) : 1;
        };
        // ImageJ stores the pages in the order TZC, the channels fastest.
        stack.writer = "ImageJ";
        stack.channels = count("channels");
        stack.times = count("frames");
        stack.slices = fields.contains("slices")
                           ? count("slices")
                           : count("images") / (stack.channels * stack.times);
        stack.slice_step = stack.channels;
        stack.time_step = stack.channels * stack.slices;
        auto unit_it = fields.find("unit");
        std::string unit = unit_it == fields.end() ? "" : unit_it->second;
        float resolution[2] = {0.f, 0.f};
        TIFFGetField(file.get(), TIFFTAG_XRESOLUTION, &resolution[0]);
        TIFFGetField(file.get(), TIFFTAG_YRESOLUTION, &resolution[1]);
        for (int a = 0; a < 2; ++a)
            if (std::isfinite(resolution[a]) && resolution[a] > 0.f)
                stack.spacing[a] = float(millimetres(1.0 / resolution[a], unit));
        auto spacing = fields.find("spacing");
        if (spacing != fields.end())
            if (std::optional<double> z = positive_number(spacing->second))
                stack.spacing[2] = float(millimetres(*z, unit));
    } else if (text.find("<OME") != text.npos) {
        auto count = [&](std::string_view key) -> std::int64_t {
            std::optional<std::string_view> v = ome_pixels_attribute(text, key);
            std::optional<double> n = v ? positive_number(*v) : std::nullopt;
            return n ? std::int64_t(*n) : 1;
        };
        stack.writer = "OME-TIFF";
        stack.channels = count("SizeC");
        stack.slices = count("SizeZ");
        stack.times = count("SizeT");
        // DimensionOrder names the axes fastest first, XY then C, Z and T in some order.
        std::optional<std::string_view> order =
            ome_pixels_attribute(text, "DimensionOrder");
        std::int64_t step = 1;
        for (char axis : order && order->size() == 5 ? order->substr(2) : "CZT") {
            std::int64_t& axis_step = axis == 'C'   ? stack.channel_step
                                      : axis == 'Z' ? stack.slice_step
                                                    : stack.time_step;
            axis_step = step;
            step *= axis == 'C'   ? stack.channels
                    : axis == 'Z' ? stack.slices
                                  : stack.times;
        }
        const char* axes[3] = {"PhysicalSizeX", "PhysicalSizeY", "PhysicalSizeZ"};
        for (int a = 0; a < 3; ++a) {
            std::optional<std::string_view> size = ome_pixels_attribute(text, axes[a]);
            std::optional<double> length = size ? positive_number(*size) : std::nullopt;
            if (!length) continue;
            std::optional<std::string_view> unit =
                ome_pixels_attribute(text, str_cat(axes[a], "Unit"));
            // OME's default unit is the micrometre.
            stack.spacing[a] = float(millimetres(*length, unit ? *unit : "um"));
        }
    }
    return stack;
}

// The pages of one volume among `pages` (the full-resolution ones): all of them, or for
// a hyperstack those of the channel and time point the options pick.
std::vector<tdir_t> volume_pages(const TiffFile& file, const StackDescription& stack,
                                 const std::vector<tdir_t>& pages,
                                 const ReadOptions& options) {
    const bool hyperstack = stack.channels > 1 || stack.times > 1;
    if (!hyperstack && (options.channel > 1 || options.time > 1))
        file.fail(
            "has one channel and one time point; --channel and --time pick those "
            "of a hyperstack");
    if (!hyperstack) return pages;
    auto counts = [&] {
        return str_cat(stack.writer, " hyperstack of ", stack.channels, " channels x ",
                       stack.slices, " slices x ", stack.times, " time points");
    };
    if ((stack.channels > 1 && options.channel == 0) ||
        (stack.times > 1 && options.time == 0))
        file.fail(str_cat("is a ", counts(), "; choose one volume with --channel 1 to ",
                          stack.channels, " and --time 1 to ", stack.times));
    if (options.channel > stack.channels || options.time > stack.times)
        file.fail(str_cat("is a ", counts(), ", which has no channel ", options.channel,
                          " at time point ", options.time));
    const std::int64_t c = std::max(options.channel, 1) - 1;
    const std::int64_t t = std::max(options.time, 1) - 1;
    if (stack.slices < 1 ||
        std::uint64_t(stack.channels * stack.slices * stack.times) > pages.size())
        file.fail(str_cat("is a ", counts(), " in ", pages.size(), " pages"));
    std::vector<tdir_t> chosen;
    for (std::int64_t z = 0; z < stack.slices; ++z)
        chosen.push_back(pages[std::size_t(c * stack.channel_step + z * stack.slice_step +
                                           t * stack.time_step)]);
    return chosen;
}

// The pages that hold full-resolution images, in file order: reduced-resolution copies
// (NewSubfileType bit 0, as the thumbnails of Zeiss LSM files) are no slices.
std::vector<tdir_t> full_resolution_pages(const TiffFile& file) {
    std::vector<tdir_t> pages;
    const tdir_t count = TIFFNumberOfDirectories(file.get());
    for (tdir_t page = 0; page < count; ++page) {
        if (!TIFFSetDirectory(file.get(), page))
            file.fail(str_cat("cannot read page ", page + 1));
        std::uint32_t subfile_type = 0;
        TIFFGetField(file.get(), TIFFTAG_SUBFILETYPE, &subfile_type);
        if (!(subfile_type & FILETYPE_REDUCEDIMAGE)) pages.push_back(page);
    }
    if (pages.empty()) file.fail("holds only reduced-resolution pages");
    return pages;
}

Volume read_multi_page(const std::string& path, const ReadOptions& options,
                       FileList* files) {
    note_read(files, path);
    file_size(path);  // a clear message for a missing file
    TiffFile file(path);
    std::vector<tdir_t> pages = full_resolution_pages(file);
    if (!TIFFSetDirectory(file.get(), pages.front()))
        file.fail(str_cat("cannot read page ", pages.front() + 1));
    const tdir_t first_page = pages.front();
    const PageLayout first = page_layout(file);
    const StackDescription stack = describe_stack(file);
    pages = volume_pages(file, stack, pages, options);
    Volume volume =
        allocate_volume(path, first.width, first.height, std::int64_t(pages.size()),
                        converted_type(first.type), options);
    volume.set_spacing(stack.spacing);
    SliceWriter slices(volume, first.type);
    for (std::size_t z = 0; z < pages.size(); ++z) {
        if (!TIFFSetDirectory(file.get(), pages[z]))
            file.fail(str_cat("cannot read page ", pages[z] + 1));
        PageLayout layout = page_layout(file);
        if (layout != first)
            file.fail(str_cat("page ", pages[z] + 1, " is ", describe(layout), ", page ",
                              first_page + 1, " is ", describe(first)));
        slices.read(file, layout, int(z));
    }
    slices.finish(path);
    return volume;
}

bool is_tiff_name(const fs::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".tif" || ext == ".tiff";
}

// The last run of digits in the file's stem: 12 for "scan_0012.tif".
std::optional<std::uint64_t> slice_number(const fs::path& file) {
    std::string stem = file.stem().string();
    auto is_digit = [](unsigned char c) { return std::isdigit(c) != 0; };
    auto last_digit = std::find_if(stem.rbegin(), stem.rend(), is_digit);
    if (last_digit == stem.rend()) return std::nullopt;
    auto before_digits = std::find_if_not(last_digit, stem.rend(), is_digit);
    const char* first = stem.data() + (before_digits.base() - stem.begin());
    const char* last = stem.data() + (last_digit.base() - stem.begin());
    std::uint64_t number = 0;
    if (std::from_chars(first, last, number).ec != std::errc()) return std::nullopt;
    return number;
}

// The TIFF files of the folder in slice-number order.
std::vector<std::string> numbered_tiffs(const std::string& folder) {
    std::vector<std::pair<std::uint64_t, std::string>> numbered;
    for (const fs::path& file : regular_files_in(folder)) {
        if (!is_tiff_name(file)) continue;
        std::optional<std::uint64_t> number = slice_number(file.filename());
        if (!number) throw Error(file.string(), "no slice number in the file name");
        numbered.emplace_back(*number, file.string());
    }
    if (numbered.empty()) throw Error(folder, "no .tif or .tiff files in this folder");
    std::sort(numbered.begin(), numbered.end());
    for (std::size_t i = 1; i < numbered.size(); ++i)
        if (numbered[i].first == numbered[i - 1].first)
            throw Error(folder,
                        str_cat(fs::path(numbered[i - 1].second).filename().string(),
                                " and ", fs::path(numbered[i].second).filename().string(),
                                " have the same slice number ", numbered[i].first));
    std::vector<std::string> files;
    for (auto& [number, file] : numbered) files.push_back(std::move(file));
    return files;
}

Volume read_folder_of_pages(const std::string& folder, const ReadOptions& options,
                            FileList* files_read) {
    std::vector<std::string> files = numbered_tiffs(folder);
    for (const std::string& file : files) note_read(files_read, file);
    Volume volume;
    PageLayout first;
    std::optional<SliceWriter> slices;  // once the first slice gives the volume's size
    for (std::size_t z = 0; z < files.size(); ++z) {
        TiffFile file(files[z]);
        PageLayout layout = page_layout(file);
        if (z == 0) {
            first = layout;
            volume = allocate_volume(folder, first.width, first.height,
                                     std::int64_t(files.size()),
                                     converted_type(first.type), options);
            slices.emplace(volume, first.type);
        } else if (layout != first) {
            file.fail(str_cat("slice is ", describe(layout), ", the first slice ",
                              fs::path(files[0]).filename().string(), " is ",
                              describe(first)));
        }
        if (TIFFNumberOfDirectories(file.get()) != 1)
            file.fail("has several pages; a folder is read as single-page slices");
        slices->read(file, layout, int(z));
    }
    slices->finish(folder);
    return volume;
}

}  // namespace

bool sniff_tiff(std::span<const std::byte> head, std::uint64_t) {
    if (head.size() < 4) return false;
    const auto* h = reinterpret_cast<const unsigned char*>(head.data());
    bool little = h[0] == 'I' && h[1] == 'I' && (h[2] == 42 || h[2] == 43) && h[3] == 0;
    bool big = h[0] == 'M' && h[1] == 'M' && h[2] == 0 && (h[3] == 42 || h[3] == 43);
    return little || big;
}

bool sniff_tiff_folder(const std::string& folder) {
    std::error_code ec;
    std::vector<fs::path> files = regular_files_in(folder, ec);
    return std::any_of(files.begin(), files.end(), is_tiff_name);
}

Volume read_tiff(const std::string& path, const ReadOptions& options, FileList* files) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) return read_folder_of_pages(path, options, files);
    return read_multi_page(path, options, files);
}

}  // namespace volvis::io
