#include "volvis/io/slice_stack.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <optional>

#include "volvis/io/raw.h"
#include "volvis/io/voxel_conversion.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"
#include "volvis/util/progress.h"

namespace volvis::io {

namespace fs = std::filesystem;

namespace {

struct Slice {
    std::uint64_t number;
    fs::path path;
};

// The number N of a file named "NAME.N", if its extension is all digits.
std::optional<std::uint64_t> slice_number(const fs::path& file) {
    std::string ext = file.extension().string();
    if (ext.size() < 2) return std::nullopt;
    std::uint64_t number = 0;
    auto [end, ec] = std::from_chars(ext.data() + 1, ext.data() + ext.size(), number);
    if (ec != std::errc() || end != ext.data() + ext.size()) return std::nullopt;
    return number;
}

// The folder and NAME of the stack that `path` names: a folder, NAME, or one slice
// NAME.N.
std::pair<fs::path, std::string> stack_folder_and_name(const std::string& path) {
    fs::path p(path);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
        std::optional<std::string> name;
        for (const fs::path& file : regular_files_in(path)) {
            if (!slice_number(file)) continue;
            std::string stem = file.stem().string();
            if (name && *name != stem)
                throw Error(
                    path, str_cat("holds the slices of more than one stack ('", *name,
                                  "', '", stem, "'); name one, e.g. ", path, "/", stem));
            name = stem;
        }
        if (!name)
            throw Error(path, "folder holds no numbered slice files NAME.1 ... NAME.N");
        return {p, *name};
    }
    if (fs::is_regular_file(p, ec) && slice_number(p))
        return {p.parent_path(), p.stem().string()};
    return {p.parent_path(), p.filename().string()};
}

std::vector<Slice> collect_slices(const std::string& path, const fs::path& folder,
                                  const std::string& name) {
    std::vector<Slice> slices;
    std::error_code ec;
    std::vector<fs::path> files =
        regular_files_in(folder.empty() ? "." : folder.string(), ec);
    if (ec)
        throw Error(path, str_cat("cannot list the folder of the stack: ", ec.message()));
    for (const fs::path& file : files) {
        std::optional<std::uint64_t> number = slice_number(file);
        if (number && file.stem() == name) slices.push_back({*number, file});
    }
    std::sort(slices.begin(), slices.end(),
              [](const Slice& a, const Slice& b) { return a.number < b.number; });
    return slices;
}

void expect_consecutive(const std::string& path, const std::vector<Slice>& slices) {
    for (std::size_t i = 1; i < slices.size(); ++i) {
        if (slices[i].number == slices[i - 1].number)
            throw Error(path, str_cat("slices ", slices[i - 1].path.filename().string(),
                                      " and ", slices[i].path.filename().string(),
                                      " have the same number"));
        if (slices[i].number != slices[i - 1].number + 1)
            throw Error(path,
                        str_cat("slice ", slices[i - 1].number + 1, " is missing (found ",
                                slices[i - 1].number, " and ", slices[i].number, ")"));
    }
}

void read_slice(const fs::path& file, std::uint64_t header_bytes,
                std::span<std::byte> voxels) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file.string(), "cannot open");
    in.seekg(std::streamoff(header_bytes));
    in.read(reinterpret_cast<char*>(voxels.data()), std::streamsize(voxels.size()));
    if (std::uint64_t(in.gcount()) != voxels.size())
        throw Error(file.string(),
                    "truncated while reading");  // the file shrank meanwhile
}

}  // namespace

std::vector<fs::path> find_slices(const std::string& path) {
    auto [folder, name] = stack_folder_and_name(path);
    std::vector<Slice> slices = collect_slices(path, folder, name);
    if (slices.empty())
        throw Error(path,
                    str_cat("no slice files ", name, ".1 ... ", name, ".N found in ",
                            folder.empty() ? "." : folder.string()));
    expect_consecutive(path, slices);
    std::vector<fs::path> files;
    for (const Slice& s : slices) files.push_back(s.path);
    return files;
}

Volume read_slice_stack(const std::string& path, const ReadOptions& options,
                        FileList* files_read) {
    if (!options.raw)
        throw Error(path,
                    "a slice stack has no header: give its layout with --raw-dims and "
                    "--raw-type");
    const RawLayout& layout = *options.raw;
    if (layout.stored)
        throw Error(path, str_cat("a slice stack of ", to_string(*layout.stored),
                                  " is not read (uint8, uint16, int16 and float32 are)"));
    std::vector<fs::path> files = find_slices(path);
    if (std::uint64_t(layout.dims.z) > files.size())
        throw Error(path, str_cat("stack has ", files.size(), " slices, fewer than the ",
                                  layout.dims.z, " asked for"));
    if (layout.dims.z > 0) files.resize(std::size_t(layout.dims.z));
    for (const fs::path& file : files) note_read(files_read, file.string());
    // Check every slice before allocating, so a bad one costs no memory.
    for (const fs::path& file : files)
        expect_voxel_bytes(file.string(), file_size(file.string()), layout.header_bytes,
                           layout.dims.x, layout.dims.y, 1, layout.type);
    Volume volume = allocate_volume(path, layout.dims.x, layout.dims.y,
                                    std::int64_t(files.size()), layout.type, options);
    volume.set_spacing(layout.spacing);
    std::size_t slice_bytes = volume.byte_size() / files.size();
    Progress progress("reading", volume.byte_size());
    ValueRangeAccumulator range;
    for (std::size_t z = 0; z < files.size(); ++z) {
        std::span<std::byte> slice = volume.bytes().subspan(z * slice_bytes, slice_bytes);
        read_slice(files[z], layout.header_bytes, slice);
        // Swapped and ranged while the slice is in cache, not in passes of their own.
        to_native_order(slice, volume.type(), layout.byte_order);
        range.add(slice, volume.type());
        progress.advance(slice_bytes);
    }
    volume.set_range(range);
    return volume;
}

}  // namespace volvis::io
