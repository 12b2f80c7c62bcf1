#include "volvis/io/volume_io.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "volvis/io/raw.h"
#include "volvis/io/slice_stack.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"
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
Volume read_folder(const std::string& path, const ReadOptions& options) {
    std::string readers;
    for (const VolumeFormat& f : volume_formats()) {
        if (!f.sniff_folder) continue;
        if (f.sniff_folder(path)) return f.read(path, options);
        readers += str_cat(readers.empty() ? "" : ", ", f.name);
    }
    throw Error(path,
                "folder holds no volume VolVis reads (folders read: " + readers + ")");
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

Volume read_volume(const std::string& path, const ReadOptions& options) {
    if (std::optional<Volume> builtin = make_builtin(path)) return std::move(*builtin);
    if (options.slice_stack) return read_slice_stack(path, options);
    if (options.raw) return read_raw(path, options);
    if (std::filesystem::is_directory(path)) return read_folder(path, options);
    return format_of(path).read(path, options);
}

const VolumeFormat& format_of(const std::string& path) {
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

void write_volume(const Volume& volume, const std::string& path,
                  const WriteOptions& options) {
    for (const VolumeFormat& f : volume_formats())
        if (f.write && has_extension(f, path)) return f.write(volume, path, options);
    std::string writable;
    for (const VolumeFormat& f : volume_formats())
        if (f.write)
            for (std::string_view ext : f.extensions)
                writable += str_cat(writable.empty() ? "" : ", ", ext);
    throw Error(path, "cannot write this format (writable: " + writable + ")");
}

}  // namespace volvis::io
