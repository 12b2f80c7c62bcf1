#include "volvis/io/dicom.h"

#include <fcntl.h>
#include <gdcmImage.h>
#include <gdcmReader.h>
#include <gdcmTrace.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "volvis/io/dicom_structure.h"
#include "volvis/io/rescale.h"
#include "volvis/io/voxel_conversion.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"
#include "volvis/util/progress.h"

namespace volvis::io {

namespace {

namespace fs = std::filesystem;

using Vec3d = std::array<double, 3>;

double dot(const Vec3d& a, const Vec3d& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

Vec3d cross(const Vec3d& a, const Vec3d& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0]};
}

std::string file_name(const std::string& path) {
    return fs::path(path).filename().string();
}

// The numbers of a multi-valued decimal string such as "-125.0\-125.0\37.5".
std::vector<double> numbers(const std::string& text) {
    std::vector<double> result;
    for (const char* at = text.c_str(); *at;) {
        char* end = nullptr;
        double v = std::strtod(at, &end);
        if (end == at) return {};
        result.push_back(v);
        at = end + std::strspn(end, " ");
        if (*at == '\\') ++at;
    }
    return result;
}

bool has_dicom_preamble(const fs::path& file) {
    char magic[4] = {};
    std::ifstream in(file, std::ios::binary);
    in.seekg(128);
    in.read(magic, sizeof magic);
    return in && std::memcmp(magic, "DICM", sizeof magic) == 0;
}

// The files directly in the folder that have the DICOM preamble, by name (so that
// messages are stable), each with its structure checked: only sound ones go to GDCM.
std::map<std::string, DicomStructure> dicom_files(const std::string& folder) {
    std::map<std::string, DicomStructure> files;
    for (const fs::path& file : regular_files_in(folder))
        if (has_dicom_preamble(file))
            files[file.string()] = check_dicom_structure(file.string());
    return files;
}

// A damaged file is an error if it may belong to the series being read (its Series
// Instance UID is that one, or lies beyond the damage), or to any series when none was
// found: better than a series that silently lacks one of its slices. Damaged files of
// other series are left out.
void check_no_damaged_slice(const std::map<std::string, DicomStructure>& files,
                            const std::optional<std::string>& series_uid) {
    for (const auto& [file, structure] : files) {
        const std::string& uid = structure.attributes.series_instance_uid;
        if (!structure.sound() && (!series_uid || uid.empty() || uid == *series_uid))
            throw Error(structure.problem);
    }
}

struct Series {
    std::string uid, description;
    std::vector<std::string> files;
};

// Groups the sound image files by Series Instance UID, in the order each series is first
// seen. DICOM files that are not images (DICOMDIR, reports) are left out.
std::vector<Series> group_series(const std::map<std::string, DicomStructure>& files) {
    std::vector<Series> all;
    for (const auto& [file, structure] : files) {
        const ImageAttributes& a = structure.attributes;
        if (!structure.sound() || a.series_instance_uid.empty() || !a.rows) continue;
        auto it = std::find_if(all.begin(), all.end(), [&](const Series& s) {
            return s.uid == a.series_instance_uid;
        });
        if (it == all.end()) {
            all.push_back({a.series_instance_uid, a.series_description, {}});
            it = all.end() - 1;
        }
        it->files.push_back(file);
    }
    return all;
}

// "UID "description" (N slices); ..." for messages.
std::string describe(const std::vector<Series>& all) {
    std::string list;
    for (const Series& s : all)
        list += str_cat(list.empty() ? "" : "; ", s.uid, " \"", s.description, "\" (",
                        s.files.size(), s.files.size() == 1 ? " file)" : " files)");
    return list;
}

const Series& choose_series(const std::string& path, const std::vector<Series>& all,
                            const std::string& wanted) {
    if (all.empty())
        throw Error(path, "no DICOM images in this folder (subfolders are not searched)");
    if (!wanted.empty()) {
        for (const Series& s : all)
            if (s.uid == wanted) return s;
        throw Error(path,
                    str_cat("no DICOM series ", wanted, " here; found: ", describe(all)));
    }
    if (all.size() == 1) return all.front();
    throw Error(path,
                str_cat("folder holds ", all.size(),
                        " DICOM series; choose one with --series UID: ", describe(all)));
}

// An image to place along the slice normal: a file of a series, or a frame of a
// multi-frame file.
struct PlacedImage {
    std::string orientation, position;  // Image Orientation and Position (Patient)
    std::string subject;                // the file that an error names
    std::string name;                   // how messages name it: "IM12.dcm", "3" (frame)
};

struct Placement {
    std::vector<std::size_t> order;  // the images' indices along the normal
    double spacing = 0.0;            // between neighbours
};

// The patient frame of a slice (DICOM's is LPS, VolVis's too): x along a row, y down
// the columns, z along their normal, from the slice's position; nullopt without valid
// Image Orientation and Position (Patient).
std::optional<Orientation> slice_orientation(const std::string& image_orientation,
                                             const std::string& image_position) {
    std::vector<double> o = numbers(image_orientation);
    std::vector<double> p = numbers(image_position);
    if (o.size() != 6 || p.size() != 3) return std::nullopt;
    // volvis::Vec3d, not this file's array of three.
    volvis::Vec3d row(o[0], o[1], o[2]), column(o[3], o[4], o[5]);
    volvis::Vec3d normal = volvis::cross(row, column);
    if (!std::isfinite(length(normal)) || length(normal) < 1e-6 ||
        !std::isfinite(p[0] + p[1] + p[2]))
        return std::nullopt;
    Orientation orientation;
    orientation.axes = {normalize(row), normalize(column), normalize(normal)};
    orientation.origin = {p[0], p[1], p[2]};
    return orientation;
}

// Relative differences in slice gaps below this are rounding in the decimal positions.
constexpr double kSpacingTolerance = 0.02;

// Orders images by Image Position (Patient) along the normal of the Image Orientation
// (Patient), the only order DICOM defines: file names, Instance Numbers and the order of
// frames in a file may be anything. The spacing is the distance between positions, which
// may differ from Slice Thickness (overlapping reconstructions). `kind` names the images
// in messages: "slice" or "frame".
Placement place_along_normal(const std::string& path,
                             const std::vector<PlacedImage>& images,
                             std::string_view kind) {
    std::vector<double> orientation;
    Vec3d normal{};
    std::vector<std::pair<double, std::size_t>> along;
    for (std::size_t i = 0; i < images.size(); ++i) {
        const PlacedImage& image = images[i];
        std::vector<double> o = numbers(image.orientation);
        std::vector<double> p = numbers(image.position);
        std::string prefix = kind == "slice" ? "" : str_cat(kind, " ", image.name, ": ");
        if (o.size() != 6 || p.size() != 3)
            throw Error(image.subject,
                        str_cat(prefix,
                                "no Image Position/Orientation (Patient) to order "
                                "the ",
                                kind, "s by"));
        if (orientation.empty()) {
            orientation = o;
            normal = cross({o[0], o[1], o[2]}, {o[3], o[4], o[5]});
        }
        for (int k = 0; k < 6; ++k)
            if (std::abs(o[k] - orientation[k]) > 1e-4)
                throw Error(image.subject, str_cat(prefix, kind,
                                                   " orientation differs from the rest "
                                                   "of the ",
                                                   kind == "slice" ? "series" : "file"));
        along.emplace_back(dot({p[0], p[1], p[2]}, normal), i);
    }
    std::sort(along.begin(), along.end());
    auto name = [&](std::size_t i) { return images[along[i].second].name; };
    for (std::size_t i = 1; i < along.size(); ++i)
        if (along[i].first - along[i - 1].first < 1e-4)
            throw Error(path, str_cat(kind, "s ", name(i - 1), " and ", name(i),
                                      " lie at the same position ", along[i].first,
                                      " mm (more than one volume in the ",
                                      kind == "slice" ? "series" : "file", "?)"));
    Placement placement;
    if (along.size() > 1)
        placement.spacing =
            (along.back().first - along.front().first) / double(along.size() - 1);
    for (std::size_t i = 1; i < along.size(); ++i) {
        double gap = along[i].first - along[i - 1].first;
        if (std::abs(gap - placement.spacing) > kSpacingTolerance * placement.spacing)
            throw Error(path, str_cat("uneven ", kind, " spacing: ", gap, " mm between ",
                                      name(i - 1), " and ", name(i), ", ",
                                      placement.spacing, " mm on average"));
    }
    for (const auto& [position, index] : along) placement.order.push_back(index);
    return placement;
}

struct SliceOrder {
    std::vector<std::string> files;  // along the slice normal
    // For a single multi-frame file with per-frame positions: the frames to read, along
    // the normal (indices in file order); empty: every frame in file order.
    std::vector<std::size_t> frames;
    double spacing = 0.0;  // between slices; 0 where no positions give it
    // The patient frame of the first slice (or frame) along the normal, where known.
    std::optional<Orientation> orientation;
};

// The frames of a multi-frame file of the enhanced SOP classes, placed by their Plane
// Position. Where the frames belong to several volumes (time points, stacks), whose
// positions repeat, `frame_group` picks one (from 1, in the order of Stack ID, then
// Temporal Position Index); without it the file is refused with what they are.
SliceOrder order_frames(const std::string& path, const std::string& file,
                        const ImageAttributes& a, int frame_group) {
    using VolumeKey = std::pair<std::string, std::uint32_t>;
    auto key_of = [](const FrameAttributes& f) {
        return VolumeKey{f.stack_id, f.temporal_position_index.value_or(0)};
    };
    std::map<VolumeKey, std::size_t> volumes;  // the frames of each
    for (const FrameAttributes& f : a.frames) ++volumes[key_of(f)];
    std::string list;
    for (const auto& [key, count] : volumes)
        list += str_cat(
            list.empty() ? "" : "; ",
            key.first.empty() ? "" : str_cat("Stack ID ", key.first, " "),
            key.second ? str_cat("Temporal Position Index ", key.second, " ") : "", count,
            " frames");
    if (volumes.size() > 1 && frame_group == 0)
        throw Error(file,
                    str_cat("holds ", volumes.size(), " volumes in its frames (", list,
                            "); choose one with --frame-group 1 to ", volumes.size()));
    if (frame_group > int(volumes.size()))
        throw Error(file, str_cat("has no frame group ", frame_group,
                                  "; its frames hold ", volumes.size(), " (", list, ")"));
    const VolumeKey chosen =
        std::next(volumes.begin(), std::max(frame_group, 1) - 1)->first;
    std::vector<PlacedImage> images;
    std::vector<std::size_t> frames;  // of the chosen volume, in file order
    for (std::size_t i = 0; i < a.frames.size(); ++i) {
        const FrameAttributes& f = a.frames[i];
        if (key_of(f) != chosen) continue;
        frames.push_back(i);
        images.push_back(
            {f.image_orientation.empty() ? a.image_orientation : f.image_orientation,
             f.image_position, file, std::to_string(i + 1)});
    }
    Placement placement = place_along_normal(path, images, "frame");
    const PlacedImage& front = images[placement.order.front()];
    SliceOrder order{{file},
                     {},
                     placement.spacing,
                     slice_orientation(front.orientation, front.position)};
    for (std::size_t k : placement.order) order.frames.push_back(frames[k]);
    return order;
}

// Orders the files of a series along the slice normal, or the frames of a series that is
// one multi-frame file with per-frame positions.
SliceOrder order_slices(const std::string& path,
                        const std::map<std::string, DicomStructure>& files,
                        const Series& series, int frame_group) {
    if (series.files.size() == 1) {
        const std::string& file = series.files.front();
        const ImageAttributes& a = files.at(file).attributes;
        bool placed = !a.frames.empty() && !a.frames.front().image_position.empty();
        if (placed) return order_frames(path, file, a, frame_group);
    }
    if (frame_group > 0)
        throw Error(path,
                    "--frame-group picks a volume of a multi-frame file with "
                    "per-frame positions; this series has none");
    if (series.files.size() == 1) {
        // A multi-frame file without per-frame positions: its first frame's place does
        // not say which way the others go.
        const ImageAttributes& a = files.at(series.files.front()).attributes;
        if (!a.number_of_frames.empty() && a.number_of_frames != "1")
            return {series.files, {}, 0.0, std::nullopt};
        return {series.files,
                {},
                0.0,
                slice_orientation(a.image_orientation, a.image_position)};
    }
    std::vector<PlacedImage> images;
    for (const std::string& file : series.files) {
        const ImageAttributes& a = files.at(file).attributes;
        images.push_back({a.image_orientation, a.image_position, file, file_name(file)});
    }
    Placement placement = place_along_normal(path, images, "slice");
    const PlacedImage& front = images[placement.order.front()];
    SliceOrder order{
        {}, {}, placement.spacing, slice_orientation(front.orientation, front.position)};
    for (std::size_t i : placement.order) order.files.push_back(series.files[i]);
    return order;
}

// The type of the stored pixel values (8, 16 or 32-bit integers, 32 or 64-bit floats).
StoredType stored_type_of(const gdcm::PixelFormat& format) {
    if (format.GetScalarType() == gdcm::PixelFormat::FLOAT32) return StoredType::Float32;
    if (format.GetScalarType() == gdcm::PixelFormat::FLOAT64) return StoredType::Float64;
    bool is_signed = format.GetPixelRepresentation() == 1;
    switch (format.GetBitsAllocated()) {
        case 8:
            return is_signed ? StoredType::Int8 : StoredType::UInt8;
        case 16:
            return is_signed ? StoredType::Int16 : StoredType::UInt16;
        default:
            return is_signed ? StoredType::Int32 : StoredType::UInt32;
    }
}

// Calls f(T{}) with T the C++ type of the stored pixel values.
template <typename F>
void visit_stored_type(const gdcm::PixelFormat& format, F&& f) {
    visit_stored_type(stored_type_of(format), [&](auto zero) {
        if constexpr (std::is_floating_point_v<decltype(zero)> || sizeof zero <= 4)
            f(zero);
    });
}

// Keeps the Bits Stored low bits of each value, sign-extended for signed data: the bits
// above them may hold overlays or noise.
template <typename T>
void keep_stored_bits(std::span<T> values, int bits) {
    using U = std::make_unsigned_t<T>;
    if (bits >= int(8 * sizeof(T))) return;
    const U mask = U((U(1) << bits) - 1), sign = U(U(1) << (bits - 1));
    for (T& v : values) {
        U u = U(U(v) & mask);
        if (std::is_signed_v<T> && (u & sign)) u = U(u | U(~mask));
        v = T(u);
    }
}

// A decimal string attribute of one value, or `missing` when the file has none.
double decimal(const std::string& file, const std::string& text, double missing,
               const char* name) {
    if (text.empty()) return missing;
    std::vector<double> values = numbers(text);
    if (values.size() != 1 || !std::isfinite(values[0]))
        throw Error(file, str_cat("invalid ", name, " '", text, "'"));
    return values[0];
}

Rescale rescale_of(const std::string& file, const ImageAttributes& a) {
    Rescale rescale{decimal(file, a.rescale_slope, 1.0, "Rescale Slope"),
                    decimal(file, a.rescale_intercept, 0.0, "Rescale Intercept")};
    if (rescale.slope == 0.0) throw Error(file, "invalid Rescale Slope 0");
    return rescale;
}

// Pixel Spacing holds the distance between rows, then between columns; x runs along a
// row, so it takes the second. Between the frames of a multi-frame file: Spacing Between
// Slices, else Slice Thickness. A spacing that is missing or not positive is 1.
Vec3d spacing_of(const ImageAttributes& a) {
    // Value i of `text` if it holds `count` numbers and that one is positive; else 0.
    auto positive = [](const std::string& text, std::size_t count, std::size_t i) {
        std::vector<double> v = numbers(text);
        return v.size() == count && std::isfinite(v[i]) && v[i] > 0 ? v[i] : 0.0;
    };
    double x = positive(a.pixel_spacing, 2, 1), y = positive(a.pixel_spacing, 2, 0);
    double z = positive(a.spacing_between_slices, 1, 0);
    if (z == 0.0) z = positive(a.slice_thickness, 1, 0);
    return {x > 0 ? x : 1.0, y > 0 ? y : 1.0, z > 0 ? z : 1.0};
}

// How a slice's pixels are laid out, from its file's attributes. VolVis makes GDCM's
// image from these rather than let GDCM's ImageReader interpret the file, which reads
// many more attributes and stops on assertions for invalid ones; so everything refused
// here never reaches GDCM.
struct SliceLayout {
    unsigned columns = 0, rows = 0, frames = 1;
    gdcm::PixelFormat format;

    // The bytes of the pixels of `slices` such slices; UINT64_MAX where that overflows,
    // which no memory budget admits.
    std::uint64_t bytes(std::uint64_t slices = 1) const {
        std::uint64_t n = format.GetBitsAllocated() / 8;
        for (std::uint64_t factor :
             {std::uint64_t(columns), std::uint64_t(rows), std::uint64_t(frames), slices})
            if (__builtin_mul_overflow(n, factor, &n)) return UINT64_MAX;
        return n;
    }
};

struct DecodedSlice {
    SliceLayout layout;
    std::vector<char> stored;  // the decoded pixel data
    double min = 0.0, max = 0.0;
    Rescale rescale;
    Vec3d spacing{1.0, 1.0, 1.0};
};

// Throws Error unless uncompressed pixel data holds the pixels of `layout`.
void check_pixel_data_length(const std::string& file, const ImageAttributes& a,
                             const SliceLayout& layout) {
    if (a.native_pixel_data_length && *a.native_pixel_data_length < layout.bytes())
        throw Error(
            file, str_cat("Pixel Data holds ", *a.native_pixel_data_length, " bytes, ",
                          layout.columns, " x ", layout.rows, " x ", layout.frames,
                          " pixels of ", layout.format.GetBitsAllocated(), " bits need ",
                          layout.bytes()));
}

SliceLayout layout_of(const std::string& file, const ImageAttributes& a) {
    auto need = [&](const std::optional<std::uint16_t>& value, const char* name) {
        if (!value) throw Error(file, str_cat("no ", name));
        return *value;
    };
    if (a.per_frame_rescale)
        throw Error(file,
                    "frames rescaled each on its own (Per-frame Functional Groups) "
                    "are not read");
    if (!a.has_pixel_data)
        throw Error(file,
                    "no Pixel Data (7fe0,0010), Float Pixel Data (7fe0,0008) or "
                    "Double Float Pixel Data (7fe0,0009)");
    if (a.photometric_interpretation != "MONOCHROME2")
        throw Error(file, str_cat("unsupported photometric interpretation '",
                                  a.photometric_interpretation,
                                  "' (only MONOCHROME2 greyscale is read)"));
    std::uint16_t samples = need(a.samples_per_pixel, "Samples per Pixel (0028,0002)");
    if (samples != 1)
        throw Error(file, str_cat("unsupported: ", samples,
                                  " samples per pixel (only greyscale, 1, is read)"));
    SliceLayout layout;
    layout.rows = need(a.rows, "Rows (0028,0010)");
    layout.columns = need(a.columns, "Columns (0028,0011)");
    if (layout.rows == 0 || layout.columns == 0)
        throw Error(file,
                    str_cat("image of ", layout.columns, " x ", layout.rows, " pixels"));
    if (!a.number_of_frames.empty()) {
        std::vector<double> frames = numbers(a.number_of_frames);
        if (frames.size() != 1 || !(frames[0] >= 1 && frames[0] <= 1e9) ||
            frames[0] != std::floor(frames[0]))
            throw Error(file,
                        str_cat("invalid Number of Frames '", a.number_of_frames, "'"));
        layout.frames = unsigned(frames[0]);
    }
    if (a.float_pixel_bytes) {
        // Parametric maps: Bits Allocated 32 or 64 as the element says, no Bits Stored,
        // High Bit or Pixel Representation (PS3.3 C.7.6.3.1.1).
        const int bits = 8 * a.float_pixel_bytes;
        if (a.bits_allocated && *a.bits_allocated != bits)
            throw Error(file, str_cat("Bits Allocated ", *a.bits_allocated, " with ",
                                      a.float_pixel_bytes == 4 ? "Float" : "Double Float",
                                      " Pixel Data, whose values are ", bits, " bits"));
        layout.format =
            gdcm::PixelFormat(a.float_pixel_bytes == 4 ? gdcm::PixelFormat::FLOAT32
                                                       : gdcm::PixelFormat::FLOAT64);
        check_pixel_data_length(file, a, layout);
        return layout;
    }
    std::uint16_t representation =
        need(a.pixel_representation, "Pixel Representation (0028,0103)");
    if (representation > 1)
        throw Error(file, str_cat("invalid Pixel Representation ", representation));
    std::uint16_t bits = need(a.bits_allocated, "Bits Allocated (0028,0100)");
    if (bits != 8 && bits != 16 && bits != 32)
        throw Error(file,
                    str_cat("unsupported pixel data: ", bits,
                            " bits allocated (8, 16 and 32-bit integers are read)"));
    std::uint16_t stored = need(a.bits_stored, "Bits Stored (0028,0101)");
    std::uint16_t high_bit = need(a.high_bit, "High Bit (0028,0102)");
    if (stored == 0 || stored > bits || high_bit + 1 != stored)
        throw Error(file, str_cat("unsupported bit layout: Bits Stored ", stored,
                                  ", High Bit ", high_bit));
    layout.format = gdcm::PixelFormat(1, bits, stored, high_bit, representation);
    check_pixel_data_length(file, a, layout);
    return layout;
}

// Uncompressed pixel data, read where the walk found it, in the machine's byte order.
void read_native_pixels(const std::string& file, const ImageAttributes& a,
                        const SliceLayout& layout, std::vector<char>& out) {
    std::ifstream in(file, std::ios::binary);
    in.seekg(std::streamoff(a.pixel_data_offset));
    in.read(out.data(), std::streamsize(out.size()));
    if (in.gcount() != std::streamsize(out.size()))
        throw Error(file, "cannot read the pixel data");
    std::size_t size = layout.format.GetBitsAllocated() / 8;
    if (a.big_endian && size > 1)
        for (std::size_t i = 0; i < out.size(); i += size)
            std::reverse(out.begin() + i, out.begin() + i + size);
}

// GDCM's decoding of the compressed pixel data into `out`; false if it fails or finds
// other pixels in the data than the attributes say (it then changes the image's pixel
// format).
bool decode_with_gdcm(const std::string& file, const SliceLayout& layout, char* out) {
    gdcm::Reader reader;
    reader.SetFileName(file.c_str());
    if (!reader.Read()) return false;
    gdcm::Image image;
    image.SetNumberOfDimensions(layout.frames > 1 ? 3 : 2);
    image.SetDimension(0, layout.columns);
    image.SetDimension(1, layout.rows);
    if (layout.frames > 1) image.SetDimension(2, layout.frames);
    image.SetPixelFormat(layout.format);
    image.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
    image.SetTransferSyntax(reader.GetFile().GetHeader().GetDataSetTransferSyntax());
    image.SetDataElement(
        reader.GetFile().GetDataSet().GetDataElement(gdcm::Tag(0x7fe0, 0x0010)));
    return image.GetBuffer(out) && image.GetPixelFormat() == layout.format;
}

// Whether `child` ends with exit status 0.
bool exited_cleanly(pid_t child) {
    int status = 0;
    while (::waitpid(child, &status, 0) < 0)
        if (errno != EINTR) return false;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// Compressed pixel data is decoded by GDCM in a child process. GDCM's decoders stop the
// program on an assertion for some corrupt streams (any libjpeg warning while it reads a
// JPEG header, for one), which cannot be told from the bytes beforehand; in a child that
// fails the read, never the program. One child decodes many files of a series in turn,
// since starting one costs more than decoding a slice (a fork of the whole process); the
// pixels come back through shared memory.
class CompressedPixels {
  public:
    CompressedPixels(const std::vector<std::string>& files,
                     const std::map<std::string, DicomStructure>& dicom)
        : files_(files), dicom_(dicom) {}
    ~CompressedPixels() { unmap(); }
    CompressedPixels(const CompressedPixels&) = delete;
    CompressedPixels& operator=(const CompressedPixels&) = delete;

    // The decoded pixels of files[index] (of `layout`), valid until the next call;
    // throws Error if they cannot be decoded.
    std::span<const char> take(std::size_t index, const SliceLayout& layout) {
        if (index < first_ || index >= first_ + layouts_.size())
            decode_batch(index, layout);
        const std::size_t k = index - first_;
        if (k >= decoded_)
            throw Error(files_[index], "cannot decode the compressed pixel data");
        return {data() + offsets_[k], std::size_t(layout.bytes())};
    }

  private:
    // Where the pixels start in the shared memory, after the count of files decoded.
    static constexpr std::size_t kHeaderBytes = 64;
    // A child decodes files until their pixels reach this size: bounded memory beside the
    // volume, and few children.
    static constexpr std::uint64_t kBatchBytes = std::uint64_t(256) << 20;

    char* data() const { return static_cast<char*>(shared_) + kHeaderBytes; }

    // Decodes, in one child, files[first] (of `layout`) and the compressed files after it
    // whose layouts are sound, up to kBatchBytes.
    void decode_batch(std::size_t first, const SliceLayout& layout) {
        unmap();
        first_ = first;
        layouts_ = {layout};
        offsets_ = {0};
        std::uint64_t bytes = layout.bytes();
        for (std::size_t i = first + 1; i < files_.size(); ++i) {
            const ImageAttributes& a = dicom_.at(files_[i]).attributes;
            if (a.native_pixel_data_length) break;
            std::optional<SliceLayout> next;
            try {
                next = layout_of(files_[i], a);
            } catch (const Error&) {  // reported when the series gets to that file
            }
            if (!next || bytes + next->bytes() > kBatchBytes) break;
            layouts_.push_back(*next);
            offsets_.push_back(bytes);
            bytes += next->bytes();
        }
        size_ = kHeaderBytes + std::size_t(bytes);
        shared_ = ::mmap(nullptr, size_, PROT_READ | PROT_WRITE,
                         MAP_SHARED | MAP_ANONYMOUS, -1, 0);
        if (shared_ == MAP_FAILED)
            throw Error(files_[first], "no memory to decode the pixel data");
        auto* done = static_cast<std::uint64_t*>(shared_);
        pid_t child = ::fork();
        if (child == 0) {
            // A dying decoder's last words are not VolVis's messages, nor its signals the
            // program's handlers' to catch.
            int null = ::open("/dev/null", O_WRONLY);
            if (null >= 0) ::dup2(null, STDERR_FILENO);
            for (int signal : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGINT, SIGTERM})
                std::signal(signal, SIG_DFL);
            for (std::size_t k = 0; k < layouts_.size(); ++k) {
                bool decoded = false;
                try {
                    decoded = decode_with_gdcm(files_[first + k], layouts_[k],
                                               data() + offsets_[k]);
                } catch (...) {
                }
                if (!decoded) ::_exit(1);
                *done = k + 1;
            }
            ::_exit(0);
        }
        if (child < 0) throw Error(files_[first], "cannot start decoding the pixel data");
        exited_cleanly(child);  // what it decoded before it failed, if it did, stays
        decoded_ = std::size_t(*done);
    }

    void unmap() {
        if (shared_ != MAP_FAILED) ::munmap(shared_, size_);
        shared_ = MAP_FAILED;
        layouts_.clear();
        decoded_ = 0;
    }

    const std::vector<std::string>& files_;
    const std::map<std::string, DicomStructure>& dicom_;
    void* shared_ = MAP_FAILED;
    std::size_t size_ = 0;
    std::size_t first_ = 0;               // the index of the batch's first file
    std::vector<SliceLayout> layouts_;    // of the batch's files
    std::vector<std::uint64_t> offsets_;  // where each one's pixels start in data()
    std::size_t decoded_ = 0;             // how many the child decoded
};

// Slice `index` of the series, files[index].
DecodedSlice decode_slice(const std::string& file, const ImageAttributes& attributes,
                          const SliceLayout& layout, std::size_t index,
                          CompressedPixels& compressed) {
    DecodedSlice slice;
    slice.layout = layout;
    if (attributes.native_pixel_data_length) {
        slice.stored.resize(layout.bytes());
        read_native_pixels(file, attributes, layout, slice.stored);
    } else {
        // Compressed pixel data has no length to check the layout against: the slice's
        // memory is taken once they have decoded, so that a corrupt header's claim of
        // gigabytes fails without them.
        std::span<const char> pixels = compressed.take(index, layout);
        slice.stored.assign(pixels.begin(), pixels.end());
    }
    visit_stored_type(layout.format, [&](auto zero) {
        using T = decltype(zero);
        std::span<T> values(reinterpret_cast<T*>(slice.stored.data()),
                            slice.stored.size() / sizeof(T));
        if constexpr (std::is_integral_v<T>)
            keep_stored_bits(values, layout.format.GetBitsStored());
        auto [lo, hi] = std::minmax_element(values.begin(), values.end());
        slice.min = double(*lo);
        slice.max = double(*hi);
    });
    slice.rescale = rescale_of(file, attributes);
    slice.spacing = spacing_of(attributes);
    return slice;
}

// A series of several files holds one frame per file, each of the first's size and format.
void check_same_layout(const std::string& file, const SliceLayout& slice,
                       const SliceLayout& first) {
    if (slice.columns != first.columns || slice.rows != first.rows || slice.frames != 1 ||
        first.frames != 1 || slice.format != first.format)
        throw Error(
            file, str_cat("slice is ", slice.columns, " x ", slice.rows, " x ",
                          slice.frames, " ", slice.format.GetScalarTypeAsString(),
                          ", the series' first ", first.columns, " x ", first.rows, " x ",
                          first.frames, " ", first.format.GetScalarTypeAsString()));
}

// The converted_type() of the stored type when nothing is rescaled; otherwise int16 or
// float32, whichever holds every rescaled value.
VoxelType choose_voxel_type(const std::vector<DecodedSlice>& slices) {
    bool identity = true, integral = true;
    double min = HUGE_VAL, max = -HUGE_VAL;
    for (const DecodedSlice& s : slices) {
        identity = identity && s.rescale.identity();
        integral = integral && s.rescale.integral();
        double a = s.rescale(s.min), b = s.rescale(s.max);
        min = std::min({min, a, b});
        max = std::max({max, a, b});
    }
    const StoredType stored = stored_type_of(slices.front().layout.format);
    if (identity) return converted_type(stored);
    // Rescaled floats stay floats, whatever the slope and intercept.
    if (stored == StoredType::Float32 || stored == StoredType::Float64)
        return VoxelType::Float32;
    return rescaled_type(min, max, integral);
}

// The voxel type when the attributes alone give it, as choose_voxel_type() would: no
// slice rescaled. Nullopt otherwise, also where an attribute is bad, which decoding then
// reports in the series' order.
std::optional<VoxelType> type_before_decoding(
    const SliceOrder& order, const std::map<std::string, DicomStructure>& files) {
    try {
        for (const std::string& file : order.files)
            if (!rescale_of(file, files.at(file).attributes).identity())
                return std::nullopt;
        const std::string& file = order.files.front();
        return converted_type(
            stored_type_of(layout_of(file, files.at(file).attributes).format));
    } catch (const Error&) {
    }
    return std::nullopt;
}

Volume decode_series(const std::string& path, const SliceOrder& order,
                     const std::map<std::string, DicomStructure>& files,
                     const ReadOptions& options) {
    // Where the voxel type is known beforehand each slice goes into the volume as soon as
    // it is decoded; otherwise every slice stays decoded until the type is known, which
    // takes all of them.
    const std::optional<VoxelType> known_type = type_before_decoding(order, files);
    std::vector<DecodedSlice> slices;
    Volume volume;
    std::optional<Progress> progress;  // once the first slice gives the series' size
    std::size_t per_frame = 0;
    ValueRangeAccumulator range;
    // Stored values that no slice rescales are converted by the rule of every reader.
    std::optional<VoxelConverter> converter;
    // Frame `frame` of the decoded slice becomes slice z of the volume.
    auto copy_frame = [&](const DecodedSlice& s, std::size_t frame, std::size_t z) {
        const std::size_t stored_bytes =
            per_frame * (s.layout.format.GetBitsAllocated() / 8);
        std::span<const char> stored(s.stored.data() + frame * stored_bytes,
                                     stored_bytes);
        if (converter) return converter->convert(std::as_bytes(stored), z * per_frame);
        visit_stored_type(s.layout.format, [&](auto zero) {
            using T = decltype(zero);
            std::span<const T> values(reinterpret_cast<const T*>(stored.data()),
                                      per_frame);
            copy_rescaled(values, s.rescale, volume, z * per_frame);
        });
        std::size_t bytes = per_frame * voxel_size(volume.type());
        range.add(volume.bytes().subspan(z * bytes, bytes), volume.type());
    };
    // The frames each slice gives the volume.
    auto frames_read = [&](const DecodedSlice& s) {
        return order.frames.empty() ? std::size_t(s.layout.frames) : order.frames.size();
    };
    auto copy_into_volume = [&](DecodedSlice& s, std::size_t i) {
        const std::size_t n = frames_read(s);
        for (std::size_t f = 0; f < n; ++f)
            copy_frame(s, order.frames.empty() ? f : order.frames[f], i * n + f);
        std::vector<char>().swap(s.stored);  // free as we go
    };
    auto allocate = [&](const DecodedSlice& first, VoxelType type) {
        volume = allocate_volume(
            path, first.layout.columns, first.layout.rows,
            std::int64_t(frames_read(first)) * std::int64_t(order.files.size()), type,
            options);
        if (std::all_of(slices.begin(), slices.end(),
                        [](const DecodedSlice& s) { return s.rescale.identity(); }))
            converter.emplace(volume, stored_type_of(first.layout.format));
    };
    CompressedPixels compressed(order.files, files);
    std::optional<SliceLayout> first_layout;
    for (const std::string& file : order.files) {
        const ImageAttributes& attributes = files.at(file).attributes;
        const SliceLayout layout = layout_of(file, attributes);
        if (!first_layout) {
            // Before anything is allocated: a header of a few bytes can claim gigabytes.
            const std::uint64_t series_bytes = layout.bytes(order.files.size());
            check_memory_budget(path, series_bytes, options);
            progress.emplace("reading", series_bytes);
            per_frame = std::size_t(layout.columns) * layout.rows;
            const std::size_t described = attributes.frames.size();
            if (!order.frames.empty() && described != layout.frames)
                throw Error(file, str_cat("Per-frame Functional Groups describe ",
                                          described, " frames of ", layout.frames));
            first_layout = layout;
        } else {
            check_same_layout(file, layout, *first_layout);
        }
        slices.push_back(
            decode_slice(file, attributes, layout, slices.size(), compressed));
        if (known_type && slices.size() == 1) allocate(slices[0], *known_type);
        if (known_type) copy_into_volume(slices.back(), slices.size() - 1);
        progress->advance(layout.bytes());
    }
    if (!known_type) {
        allocate(slices.front(), choose_voxel_type(slices));
        for (std::size_t i = 0; i < slices.size(); ++i) copy_into_volume(slices[i], i);
    }
    const DecodedSlice& first = slices.front();
    double z = order.spacing > 0 ? order.spacing : first.spacing[2];
    volume.set_spacing({float(first.spacing[0]), float(first.spacing[1]), float(z)});
    if (converter)
        converter->finish(path);
    else
        volume.set_range(range);
    volume.set_orientation(order.orientation);
    return volume;
}

}  // namespace

bool sniff_dicom(std::span<const std::byte> head, std::uint64_t) {
    return head.size() >= 132 && std::memcmp(head.data() + 128, "DICM", 4) == 0;
}

bool sniff_dicom_folder(const std::string& folder) {
    std::error_code ec;
    std::vector<fs::path> files = regular_files_in(folder, ec);
    return std::any_of(files.begin(), files.end(), has_dicom_preamble);
}

Volume read_dicom(const std::string& path, const ReadOptions& options, FileList* files) {
    // GDCM prints what it tolerates and what it fails at; what VolVis cannot read becomes
    // its own one-line error instead.
    gdcm::Trace::WarningOff();
    gdcm::Trace::ErrorOff();
    std::error_code ec;
    bool is_folder = fs::is_directory(path, ec);
    if (!is_folder) {  // the file asked for: its own problem first
        DicomStructure self = check_dicom_structure(path);
        if (!self.sound()) throw Error(self.problem);
    }
    fs::path folder = is_folder ? fs::path(path) : fs::path(path).parent_path();
    if (folder.empty()) folder = ".";
    std::map<std::string, DicomStructure> dicom = dicom_files(folder.string());
    std::string wanted = options.series;
    if (wanted.empty() && !is_folder) {
        auto self = dicom.find((folder / fs::path(path).filename()).string());
        if (self == dicom.end() || !self->second.attributes.rows)
            throw Error(path, "not a DICOM image");
        wanted = self->second.attributes.series_instance_uid;
    }
    std::vector<Series> all = group_series(dicom);
    if (all.empty()) check_no_damaged_slice(dicom, std::nullopt);
    const Series& series = choose_series(path, all, wanted);
    check_no_damaged_slice(dicom, series.uid);
    SliceOrder order = order_slices(path, dicom, series, options.frame_group);
    for (const std::string& file : order.files) note_read(files, file);
    return decode_series(path, order, dicom, options);
}

}  // namespace volvis::io
