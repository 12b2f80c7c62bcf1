// Reading and writing volumes: one reader (and optionally one writer) per format, chosen
// by magic bytes first and file-name extension second.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volvis/volume/volume.h"

namespace volvis::io {

enum class ByteOrder { Little, Big };
ByteOrder parse_byte_order(std::string_view name);  // "little" / "big"; throws Error
std::string_view to_string(ByteOrder order);

// The layout of headerless voxel data, as given on the command line for raw files and
// numbered slice stacks.
struct RawLayout {
    // For a slice stack z is the number of slices, 0 meaning all that are found.
    Vec3i dims{0, 0, 0};
    VoxelType type = VoxelType::UInt8;
    ByteOrder byte_order = ByteOrder::Little;
    std::uint64_t header_bytes = 0;  // skipped at the start of the file (of each slice)
    Vec3f spacing{1.f, 1.f, 1.f};
};

// Readers refuse volumes whose voxels would take more than this many bytes.
constexpr std::uint64_t kDefaultMaxMemory = std::uint64_t(8) << 30;

struct ReadOptions {
    std::uint64_t max_memory = kDefaultMaxMemory;
    // Set for headerless input: the path is a raw file, or with slice_stack a stack.
    std::optional<RawLayout> raw;
    bool slice_stack = false;
    // DICOM: the Series Instance UID to read from a folder that holds several series.
    std::string series;
};

struct WriteOptions {
    bool gzip = false;  // for formats that can compress (NRRD)
};

struct VolumeFormat {
    std::string_view name;                     // shown in messages, e.g. "AVS field"
    std::vector<std::string_view> extensions;  // lower case, with the dot: ".nii.gz"
    // True if the first bytes of a file (up to 512) identify this format; null when the
    // format has no magic. file_size is the whole file's size.
    bool (*sniff)(std::span<const std::byte> head, std::uint64_t file_size) = nullptr;
    Volume (*read)(const std::string& path, const ReadOptions& options) = nullptr;
    // Null for read-only formats. Writers go through AtomicFile.
    void (*write)(const Volume& volume, const std::string& path,
                  const WriteOptions& options) = nullptr;
    // Null unless the format reads a whole folder (a DICOM series, numbered TIFF slices):
    // true if the folder holds files of this format, which read() is then given.
    bool (*sniff_folder)(const std::string& folder) = nullptr;
};

// Every format known, in the order magic bytes are tried.
std::span<const VolumeFormat> volume_formats();

// Reads "builtin:NAME[:N]", a raw file or slice stack (options.raw), or a file of any
// known format. Throws Error with a one-line message naming the file and the problem.
Volume read_volume(const std::string& path, const ReadOptions& options = {});
// The format of the file `path` (not a folder), as read_volume() picks it: by magic bytes,
// else by extension; throws Error if none fits.
const VolumeFormat& format_of(const std::string& path);

// Writes in the format given by the extension of `path`; throws Error if none can write
// it.
void write_volume(const Volume& volume, const std::string& path,
                  const WriteOptions& options = {});

}  // namespace volvis::io
