#include "volvis/io/tiff.h"

#include <tiffio.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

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
    VoxelType type = VoxelType::UInt8;

    bool operator==(const PageLayout&) const = default;
};

std::string describe(const PageLayout& layout) {
    return str_cat(layout.width, " x ", layout.height, " ", to_string(layout.type));
}

VoxelType page_voxel_type(const TiffFile& file, std::uint16_t bits,
                          std::uint16_t format) {
    if (bits == 8 && format == SAMPLEFORMAT_UINT) return VoxelType::UInt8;
    if (bits == 16 && format == SAMPLEFORMAT_UINT) return VoxelType::UInt16;
    if (bits == 16 && format == SAMPLEFORMAT_INT) return VoxelType::Int16;
    if (bits == 32 && format == SAMPLEFORMAT_IEEEFP) return VoxelType::Float32;
    const char* kind = format == SAMPLEFORMAT_INT      ? "signed"
                       : format == SAMPLEFORMAT_IEEEFP ? "float"
                                                       : "unsigned";
    file.fail(str_cat("unsupported samples: ", bits, "-bit ", kind,
                      " (8-bit, 16-bit and 32-bit float greyscale are read)"));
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
    layout.type = page_voxel_type(file, bits, format);
    return layout;
}

// Reads the current page, striped or tiled, into `out` (one page of voxels).
void read_page(const TiffFile& file, const PageLayout& layout, std::byte* out) {
    TIFF* tiff = file.get();
    const std::size_t pixel = voxel_size(layout.type), row = layout.width * pixel;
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

std::span<std::byte> slice_bytes(Volume& volume, int z) {
    std::size_t bytes =
        std::size_t(volume.dims().x) * volume.dims().y * voxel_size(volume.type());
    return volume.bytes().subspan(std::size_t(z) * bytes, bytes);
}

// Adds a page that was just read to the range while it is in cache, and counts it.
void add_page(const Volume& volume, std::span<const std::byte> page,
              ValueRangeAccumulator& range, Progress& progress) {
    range.add(page, volume.type());
    progress.advance(page.size());
}

Volume read_multi_page(const std::string& path, const ReadOptions& options,
                       FileList* files) {
    note_read(files, path);
    file_size(path);  // a clear message for a missing file
    TiffFile file(path);
    tdir_t pages = TIFFNumberOfDirectories(file.get());
    PageLayout first = page_layout(file);
    Volume volume =
        allocate_volume(path, first.width, first.height, pages, first.type, options);
    Progress progress("reading", volume.byte_size());
    ValueRangeAccumulator range;
    for (tdir_t page = 0; page < pages; ++page) {
        if (!TIFFSetDirectory(file.get(), page))
            file.fail(str_cat("cannot read page ", page + 1));
        PageLayout layout = page_layout(file);
        if (layout != first)
            file.fail(str_cat("page ", page + 1, " is ", describe(layout), ", page 1 is ",
                              describe(first)));
        std::span<std::byte> slice = slice_bytes(volume, int(page));
        read_page(file, layout, slice.data());
        add_page(volume, slice, range, progress);
    }
    volume.set_range(range);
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
    std::optional<Progress> progress;  // once the first slice gives the volume's size
    ValueRangeAccumulator range;
    for (std::size_t z = 0; z < files.size(); ++z) {
        TiffFile file(files[z]);
        PageLayout layout = page_layout(file);
        if (z == 0) {
            first = layout;
            volume = allocate_volume(folder, first.width, first.height,
                                     std::int64_t(files.size()), first.type, options);
            progress.emplace("reading", volume.byte_size());
        } else if (layout != first) {
            file.fail(str_cat("slice is ", describe(layout), ", the first slice ",
                              fs::path(files[0]).filename().string(), " is ",
                              describe(first)));
        }
        if (TIFFNumberOfDirectories(file.get()) != 1)
            file.fail("has several pages; a folder is read as single-page slices");
        std::span<std::byte> slice = slice_bytes(volume, int(z));
        read_page(file, layout, slice.data());
        add_page(volume, slice, range, *progress);
    }
    volume.set_range(range);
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
