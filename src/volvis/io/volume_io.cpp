#include "volvis/io/volume_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <new>

#include "volvis/io/hdf5.h"
#include "volvis/io/header_fields.h"
#include "volvis/io/raw.h"
#include "volvis/io/slice_stack.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"
#include "volvis/util/printable.h"
#include "volvis/util/same_file.h"
#include "volvis/volume/phantoms.h"

namespace volvis::io {

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

bool has_extension(const VolumeFormat& format, const std::string& path) {
    std::string name = lower(path);
    return std::any_of(format.extensions.begin(), format.extensions.end(),
                       [&](std::string_view ext) { return name.ends_with(ext); });
}

std::string known_formats() {
    std::string list;
    for (const VolumeFormat& f : volume_formats()) {
        if (!list.empty()) list += ", ";
        list += f.name;
        for (std::string_view ext : f.extensions) list += str_cat(" ", ext);
    }
    return list;
}

// Folders have no first bytes to sniff, so each folder-reading format looks inside.
Volume read_folder(const std::string& path, const ReadOptions& options, FileList* files) {
    std::string readers;
    for (const VolumeFormat& f : volume_formats()) {
        if (!f.sniff_folder) continue;
        if (f.sniff_folder(path)) return f.read(path, options, files);
        readers += str_cat(readers.empty() ? "" : ", ", f.name);
    }
    throw Error(path,
                "folder holds no volume VolVis reads (folders read: " + readers + ")");
}

// The format of the file `path`: by magic bytes, else by extension.
const VolumeFormat& detect_format(const std::string& path) {
    // FILE:/DATASET names a dataset inside an HDF5 file, not a file.
    if (is_hdf5_dataset_path(path))
        for (const VolumeFormat& f : volume_formats())
            if (f.read == read_hdf5) return f;
    std::uint64_t size = file_size(path);
    std::vector<std::byte> head(std::min<std::uint64_t>(size, 512));
    {
        std::ifstream in(path, std::ios::binary);
        if (!in) throw Error(path, "cannot open");
        in.read(reinterpret_cast<char*>(head.data()), std::streamsize(head.size()));
    }
    for (const VolumeFormat& f : volume_formats())
        if (f.sniff && f.sniff(head, size)) return f;
    for (const VolumeFormat& f : volume_formats())
        if (has_extension(f, path)) return f;
    throw Error(path, "unknown volume format (known: " + known_formats() + ")");
}

Volume read_any(const std::string& path, const ReadOptions& options, FileList* files) {
    if (std::optional<Volume> builtin = make_builtin(path)) return std::move(*builtin);
    if (options.slice_stack) return read_slice_stack(path, options, files);
    if (options.raw) return read_raw(path, options, files);
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) return read_folder(path, options, files);
    return detect_format(path).read(path, options, files);
}

// Runs `f`, which reads or writes `path`, turning whatever it throws into one printable
// line that starts with the path: the Errors of the readers and writers (whose messages
// quote names and values from the files), and what the standard library throws.
template <typename F>
auto as_one_line_error(const std::string& path, F&& f) {
    try {
        return f();
    } catch (const Error& e) {
        throw Error(printable(e.what()));
    } catch (const std::filesystem::filesystem_error& e) {
        // "filesystem error: status: File name too long [NAME]": the name, cut short,
        // and the problem.
        std::string name = e.path1().empty() ? "" : quoted_excerpt(e.path1().string());
        throw Error(printable(path),
                    str_cat(name, name.empty() ? "" : ": ", e.code().message()));
    } catch (const std::bad_alloc&) {
        throw Error(printable(path), "out of memory");
    } catch (const std::exception& e) {  // std::length_error and the like
        throw Error(printable(path), printable(e.what()));
    }
}

std::string writable_extensions() {
    std::string writable;
    for (const VolumeFormat& f : volume_formats())
        if (f.write)
            for (std::string_view ext : f.extensions)
                writable += str_cat(writable.empty() ? "" : ", ", ext);
    return writable;
}

// The writer for `path`, with options.format set to the extension it writes.
const VolumeFormat& find_writer(const std::string& path, WriteOptions& options) {
    if (!options.format.empty()) {
        options.format = lower(options.format);
        if (!options.format.starts_with('.')) options.format = "." + options.format;
        for (const VolumeFormat& f : volume_formats())
            if (f.write &&
                std::ranges::find(f.extensions, options.format) != f.extensions.end())
                return f;
        throw Error(
            path, str_cat("format '", options.format,
                          "' cannot be written (writable: ", writable_extensions(), ")"));
    }
    for (const VolumeFormat& f : volume_formats()) {
        if (!f.write) continue;
        std::string name = lower(path);
        for (std::string_view ext : f.extensions)
            if (name.ends_with(ext)) {
                options.format = std::string(ext);
                return f;
            }
    }
    if (is_standard_output(path))
        throw Error("-", str_cat("standard output has no extension to choose the format "
                                 "by: name one (--format nrrd, say; writable: ",
                                 writable_extensions(), ")"));
    throw Error(path,
                "cannot write this format (writable: " + writable_extensions() + ")");
}

// True unless `path` is standard output or names (through its links) an existing file
// that is not a regular one: a device, a FIFO, a socket.
bool is_regular_or_new(const std::string& path) {
    if (is_standard_output(path)) return false;
    struct stat st {};
    return ::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode);
}

// `path` without the slashes a shell's completion leaves after a folder ("x.ome.zarr/").
std::string without_trailing_slashes(const std::string& path) {
    std::string::size_type end = path.find_last_not_of('/');
    return end == std::string::npos ? path : path.substr(0, end + 1);
}

// The writer for `path` (trailing slashes allowed only for a folder format), with the
// options it is given checked against it and options.format set to the extension it
// writes; `path` becomes the name to write.
const VolumeFormat& checked_writer(std::string& path, WriteOptions& options) {
    const std::string name = without_trailing_slashes(path);
    const VolumeFormat& format = find_writer(name, options);
    if (name != path && !format.sniff_folder)
        throw Error(path, str_cat("names a folder, but ", format.name,
                                  " is written as a file (drop the trailing /)"));
    if (!options.compression.empty() && !format.sniff_folder)
        throw Error(
            path, str_cat("chunk compression ('", options.compression,
                          "') is for OME-Zarr stores; ", format.name, " is not chunked"));
    path = name;
    return format;
}

}  // namespace

ByteOrder parse_byte_order(std::string_view name) {
    if (name == "little" || name == "le") return ByteOrder::Little;
    if (name == "big" || name == "be") return ByteOrder::Big;
    throw Error(str_cat("unknown byte order '", name, "' (known: little, big)"));
}

std::string_view to_string(ByteOrder order) {
    return order == ByteOrder::Little ? "little" : "big";
}

Volume read_volume(const std::string& path, const ReadOptions& options, FileList* files) {
    return as_one_line_error(path, [&] { return read_any(path, options, files); });
}

const VolumeFormat& format_of(const std::string& path) {
    return *as_one_line_error(path, [&] { return &detect_format(path); });
}

FileList volume_output_files(const std::string& path, const WriteOptions& options) {
    return as_one_line_error(path, [&] {
        WriteOptions resolved = options;
        std::string name = path;
        const VolumeFormat& format = checked_writer(name, resolved);
        return format.output_files(name, resolved);
    });
}

bool keeps_orientation(const Volume& volume, const std::string& path,
                       const WriteOptions& options) {
    if (!volume.orientation()) return true;
    return as_one_line_error(path, [&] {
        WriteOptions resolved = options;
        std::string name = path;
        const VolumeFormat& format = checked_writer(name, resolved);
        return format.keeps_orientation &&
               format.keeps_orientation(*volume.orientation());
    });
}

void write_volume(const Volume& volume, const std::string& given_path,
                  const WriteOptions& options) {
    as_one_line_error(given_path, [&] {
        WriteOptions resolved = options;
        std::string path = given_path;
        const VolumeFormat& format = checked_writer(path, resolved);
        FileList outputs = format.output_files(path, resolved);
        if (outputs.size() > 1 && !is_regular_or_new(path))
            throw Error(path,
                        str_cat(is_standard_output(path) ? "is standard output"
                                                         : "is not a regular file",
                                ", and ", resolved.format, " writes ", outputs.size(),
                                " files, the others beside it; choose a format of "
                                "one file (.nrrd, .mha, .fld)"));
        for (const std::string& output : outputs) {
            const std::string* input = find_same_file(output, options.inputs);
            if (!input) continue;
            throw Error(path, str_cat(output == path ? "" : output,
                                      output == path ? "" : ", written with it, ",
                                      "would overwrite the input ", *input,
                                      "; nothing was written (choose another output "
                                      "name)"));
        }
        format.write(volume, path, resolved);
    });
}

}  // namespace volvis::io
