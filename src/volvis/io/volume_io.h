// Reading and writing volumes: one reader (and optionally one writer) per format, chosen
// by magic bytes first and file-name extension second.
//
// A read can list the files it took bytes from, and a write refuses to replace any file
// it is given as an input: `volvis convert be.nhdr be.mhd` would otherwise write be.raw
// over the be.raw it is converting.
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

// The element types voxel files store, of which the voxel types are four; readers convert
// the others (io/voxel_conversion.h).
enum class StoredType {
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Float32,
    Float64
};

// The layout of headerless voxel data, as given on the command line for raw files and
// numbered slice stacks.
struct RawLayout {
    // For a slice stack z is the number of slices, 0 meaning all that are found.
    Vec3i dims{0, 0, 0};
    VoxelType type = VoxelType::UInt8;
    ByteOrder byte_order = ByteOrder::Little;
    std::uint64_t header_bytes = 0;  // skipped at the start of the file (of each slice)
    Vec3f spacing{1.f, 1.f, 1.f};
    // Set where the file stores another type than `type` (raw files of int8, int32,
    // float64, ...), which is then converted_type(*stored) and read converted.
    std::optional<StoredType> stored = std::nullopt;
};

// The files a read takes bytes from, in the order it opens them: the file named, the data
// file its header names, every slice of a stack or series.
using FileList = std::vector<std::string>;

// Readers refuse volumes whose voxels would take more than this many bytes.
constexpr std::uint64_t kDefaultMaxMemory = std::uint64_t(8) << 30;

struct ReadOptions {
    std::uint64_t max_memory = kDefaultMaxMemory;
    // Set for headerless input: the path is a raw file, or with slice_stack a stack.
    std::optional<RawLayout> raw;
    bool slice_stack = false;
    // DICOM: the Series Instance UID to read from a folder that holds several series.
    std::string series;
    // DICOM: the volume (1, 2, ...) to read from a multi-frame file whose frames hold
    // several (time points, stacks); 0: the file must hold one.
    int frame_group = 0;
    // TIFF: the channel and time point (1, 2, ...) to read from an ImageJ or OME
    // hyperstack; 0: the file must have one.
    int channel = 0, time = 0;
};

struct WriteOptions {
    bool gzip = false;  // for formats that can compress (NRRD)
    // The chunk compression of OME-Zarr stores: "none", "zlib" or "blosc"; empty: blosc.
    std::string compression;
    // The format to write, as its extension (".nrrd", ".nhdr"; "nrrd" will do). Empty:
    // the extension of the path. Needed where the path has none, as "-" (standard
    // output) or a device such as /dev/null.
    std::string format;
    // Files the write must not replace, as the files the volume was read from: if one of
    // the files the write would write is one of them (the same device and inode), it
    // throws Error before writing anything.
    FileList inputs;
};

struct VolumeFormat {
    std::string_view name;                     // shown in messages, e.g. "AVS field"
    std::vector<std::string_view> extensions;  // lower case, with the dot: ".nii.gz"
    // True if the first bytes of a file (up to 512) identify this format; null when the
    // format has no magic. file_size is the whole file's size.
    bool (*sniff)(std::span<const std::byte> head, std::uint64_t file_size) = nullptr;
    // Appends every file it reads to `files` unless that is null.
    Volume (*read)(const std::string& path, const ReadOptions& options,
                   FileList* files) = nullptr;
    // Null for read-only formats. Writers go through AtomicFile, so "-" is standard
    // output.
    void (*write)(const Volume& volume, const std::string& path,
                  const WriteOptions& options) = nullptr;
    // Null unless the format reads a whole folder (a DICOM series, numbered TIFF slices):
    // true if the folder holds files of this format, which read() is then given.
    bool (*sniff_folder)(const std::string& folder) = nullptr;
    // Set where write is: the files write(volume, path, options) writes, `path` among them
    // (a detached header's data file too).
    FileList (*output_files)(const std::string& path,
                             const WriteOptions& options) = nullptr;
    // Null where write is null or writes no orientation: whether the file write() writes
    // keeps `orientation` (OME-Zarr stores translations only, NIfTI patient frames only).
    bool (*keeps_orientation)(const Orientation& orientation) = nullptr;
};

// Every format known, in the order magic bytes are tried.
std::span<const VolumeFormat> volume_formats();

// Reads "builtin:NAME[:N]", a raw file or slice stack (options.raw), a dataset of an
// HDF5 file as FILE:/PATH/TO/DATASET, or a file of any known format, and appends the files it read to `files` unless that is null. Throws
// Error with a one-line message naming the file and the problem, and nothing else: what
// the system or a library throws (std::filesystem_error, std::bad_alloc, ...) becomes
// such an Error, with bytes that are not printable escaped.
Volume read_volume(const std::string& path, const ReadOptions& options = {},
                   FileList* files = nullptr);
// The format of the file `path` (not a folder), as read_volume() picks it: by magic bytes,
// else by extension (HDF5 for FILE:/DATASET); throws Error if none fits.
const VolumeFormat& format_of(const std::string& path);

// The files write_volume(volume, path, options) writes: `path`, and the data file of a
// detached header (.nhdr, .mhd, .dat) or the header of a .raw. Throws Error as
// write_volume does if no format can write `path`.
FileList volume_output_files(const std::string& path, const WriteOptions& options = {});

// Whether write_volume(volume, path, options) keeps the volume's orientation; true for a
// volume without one. Throws Error as write_volume does if no format can write `path`.
bool keeps_orientation(const Volume& volume, const std::string& path,
                       const WriteOptions& options = {});

// Writes in the format options.format or the extension of `path` names; "-" is standard
// output. Throws Error, before anything is written, if no format can write it, if one of
// the files it writes is one of options.inputs, or if a format of two files (a detached
// header) is asked to go to standard output, a device or a FIFO (its data file would land
// beside it, in /dev say); else as the writer and AtomicFile do, also as one line.
void write_volume(const Volume& volume, const std::string& path,
                  const WriteOptions& options = {});

}  // namespace volvis::io
