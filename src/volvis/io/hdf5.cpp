#include "volvis/io/hdf5.h"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "volvis/io/bdv_xml.h"
#include "volvis/io/hdf5_layout.h"
#include "volvis/io/hdf5_reply.h"
#include "volvis/io/header_fields.h"
#include "volvis/io/voxel_conversion.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

constexpr char kSignature[] = "\x89HDF\r\n\x1a\n";

// An HDF5 identifier, closed by `close` when it goes.
class Handle {
  public:
    Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    ~Handle() {
        if (id_ >= 0) close_(id_);
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    hid_t get() const { return id_; }
    bool valid() const { return id_ >= 0; }
    // Closes what it holds and takes `id`.
    void reset(hid_t id) {
        if (id_ >= 0) close_(id_);
        id_ = id;
    }

  private:
    hid_t id_;
    herr_t (*close_)(hid_t);
};

bool is_regular_file(const std::string& path) {
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

// True if every group on the way to `name` and `name` itself exist.
bool object_exists(hid_t file, const std::string& name) {
    for (std::size_t at = name.find('/', 1);; at = name.find('/', at + 1)) {
        std::string prefix = name.substr(0, at);
        if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
        if (at == std::string::npos) return true;
    }
}

// Adds the name of each dataset of the file to a list.
herr_t collect_dataset(hid_t, const char* name, const H5O_info_t* info, void* data) {
    if (info->type != H5O_TYPE_DATASET) return 0;
    auto* names = static_cast<std::vector<std::string>*>(data);
    names->push_back(str_cat("/", name));
    return 0;
}

hid_t memory_type(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return H5T_NATIVE_UINT8;
        case VoxelType::UInt16:
            return H5T_NATIVE_UINT16;
        case VoxelType::Int16:
            return H5T_NATIVE_INT16;
        case VoxelType::Float32:
            break;
    }
    return H5T_NATIVE_FLOAT;
}

// An Imaris attribute: a number written as an array of one-character strings.
std::optional<double> imaris_number(hid_t object, const char* name) {
    // A number is a few characters; a damaged file's size is not allocated.
    constexpr std::size_t kMaxTextBytes = 1024;
    if (H5Aexists(object, name) <= 0) return std::nullopt;
    Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
    if (!attribute.valid()) return std::nullopt;
    Handle type(H5Aget_type(attribute.get()), H5Tclose);
    Handle space(H5Aget_space(attribute.get()), H5Sclose);
    hssize_t count = H5Sget_simple_extent_npoints(space.get());
    if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING ||
        H5Tis_variable_str(type.get()) || count < 1 ||
        H5Tget_size(type.get()) > kMaxTextBytes / std::size_t(count))
        return std::nullopt;
    std::string text(std::size_t(count) * H5Tget_size(type.get()), '\0');
    if (H5Aread(attribute.get(), type.get(), text.data()) < 0) return std::nullopt;
    return parse_imaris_number(text);
}

// What the file says of its Imaris image.
ImarisImage imaris_image(hid_t file) {
    ImarisImage image;
    Handle channel(H5Gopen2(file, kImarisChannel, H5P_DEFAULT), H5Gclose);
    const char* sizes[3] = {"ImageSizeX", "ImageSizeY", "ImageSizeZ"};
    for (int axis = 0; axis < 3 && channel.valid(); ++axis)
        image.size[axis] = imaris_number(channel.get(), sizes[axis]);
    if (!object_exists(file, kImarisImage)) return image;
    Handle group(H5Gopen2(file, kImarisImage, H5P_DEFAULT), H5Gclose);
    for (int axis = 0; axis < 3; ++axis) {
        image.extent_min[axis] =
            imaris_number(group.get(), str_cat("ExtMin", axis).c_str());
        image.extent_max[axis] =
            imaris_number(group.get(), str_cat("ExtMax", axis).c_str());
    }
    return image;
}

// Memory shared with the child processes that run the HDF5 library, unmapped when it
// goes.
class SharedMemory {
  public:
    SharedMemory(const std::string& path, std::size_t bytes) : bytes_(bytes) {
        void* memory = ::mmap(nullptr, std::max<std::size_t>(bytes, 1),
                              PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
        if (memory == MAP_FAILED) throw Error(path, "out of memory");
        data_ = static_cast<std::byte*>(memory);
    }
    ~SharedMemory() { ::munmap(data_, std::max<std::size_t>(bytes_, 1)); }
    SharedMemory(const SharedMemory&) = delete;
    SharedMemory& operator=(const SharedMemory&) = delete;
    std::byte* data() const { return data_; }
    std::size_t size() const { return bytes_; }

  private:
    std::byte* data_ = nullptr;
    std::size_t bytes_;
};

// Runs `f(reply)` in a child process and returns the reply it wrote (kHdf5ReplyBytes).
// The HDF5 library dereferences what some damaged files hold and dies rather than failing
// (the hdf5 fuzz target found such files in seconds); in a child that fails the read
// only, as GDCM's decoding does for DICOM. An Error that `f` throws comes back with its
// message.
template <typename F>
std::vector<std::byte> run_in_child(const std::string& path, F&& f) {
    SharedMemory reply(path, kHdf5ReplyBytes);
    const std::span<std::byte> bytes(reply.data(), reply.size());
    pid_t child = ::fork();
    if (child == 0) {
        // A dying library's last words are not VolVis's messages, nor its signals the
        // program's handlers' to catch.
        int null = ::open("/dev/null", O_WRONLY);
        if (null >= 0) ::dup2(null, STDERR_FILENO);
        for (int signal : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGINT, SIGTERM})
            std::signal(signal, SIG_DFL);
        int status = 0;
        try {
            H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // it would print its errors
            f(bytes);
        } catch (const Error& e) {
            encode_hdf5_error(e.what(), bytes);
            status = 1;
        } catch (...) {
            status = 2;
        }
        ::_exit(status);
    }
    if (child < 0) throw Error(path, "cannot start a process to read the file");
    int status = 0;
    while (::waitpid(child, &status, 0) < 0)
        if (errno != EINTR) throw Error(path, "lost the process reading the file");
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
        return std::vector<std::byte>(bytes.begin(), bytes.end());
    if (WIFEXITED(status) && WEXITSTATUS(status) == 1)
        throw Error(decode_hdf5_error(path, bytes));
    throw Error(path, "the HDF5 library failed on the file (it is damaged)");
}

// A dataset opened for reading: the file, the dataset, its space and shape.
struct OpenDataset {
    Handle file{-1, H5Fclose};
    Handle dataset{-1, H5Dclose};
    Handle space{-1, H5Sclose};
    std::vector<hsize_t> shape;
};

// The names of the datasets of the file.
std::vector<std::string> list_datasets(const std::string& path, hid_t file) {
    std::vector<std::string> names;
    if (H5Ovisit(file, H5_INDEX_NAME, H5_ITER_NATIVE, collect_dataset, &names) < 0)
        throw Error(path, "cannot list the datasets of the file");
    return names;
}

// Opens `name` in the file, or its default dataset when `name` is empty (and sets it).
void open_dataset(const std::string& path, const std::string& file_name,
                  std::string& name, OpenDataset& d) {
    d.file.reset(H5Fopen(file_name.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    if (!d.file.valid()) throw Error(path, "not an HDF5 file, or a damaged one");
    if (name.empty())
        name = default_hdf5_dataset(path, list_datasets(path, d.file.get()));
    if (!object_exists(d.file.get(), name))
        throw Error(path, str_cat("no dataset ", quoted_excerpt(name)));
    d.dataset.reset(H5Dopen2(d.file.get(), name.c_str(), H5P_DEFAULT));
    if (!d.dataset.valid())
        throw Error(path, str_cat(quoted_excerpt(name), " is not a dataset"));
    d.space.reset(H5Dget_space(d.dataset.get()));
    int rank = d.space.valid() ? H5Sget_simple_extent_ndims(d.space.get()) : -1;
    d.shape.assign(std::size_t(std::clamp(rank, 0, H5S_MAX_RANK)), 0);
    if (rank < 0 || rank > H5S_MAX_RANK ||
        H5Sget_simple_extent_dims(d.space.get(), d.shape.data(), nullptr) != rank)
        throw Error(path,
                    str_cat("cannot read the shape of dataset ", quoted_excerpt(name)));
    check_hdf5_shape(path, name, d.shape);
}

// Finds the dataset that `where` names and writes it as the reply.
void inspect(const std::string& path, const Hdf5Path& where, std::span<std::byte> reply) {
    std::string name = where.dataset;
    OpenDataset d;
    open_dataset(path, where.file, name, d);
    Handle type(H5Dget_type(d.dataset.get()), H5Tclose);
    if (!type.valid()) throw Error(path, "cannot read the dataset's type");
    Hdf5Dataset dataset =
        hdf5_dataset(name, d.shape,
                     hdf5_stored_type(path, H5Tget_class(type.get()),
                                      H5Tget_size(type.get()), H5Tget_sign(type.get())));
    if (name == str_cat(kImarisChannel, "/Data"))
        apply_imaris_image(imaris_image(d.file.get()), dataset);
    check_hdf5_dataset(path, dataset);
    encode_hdf5_dataset(dataset, reply);
}

// Reads the first dims[0] x dims[1] x dims[2] values of the dataset as `type` into `out`.
void read_dataset(const std::string& path, const std::string& file_name,
                  const Hdf5Dataset& dataset, VoxelType type, std::byte* out) {
    std::string name = dataset.name;
    OpenDataset d;
    open_dataset(path, file_name, name, d);
    const std::size_t rank = d.shape.size();
    std::vector<hsize_t> start(rank, 0), count(rank, 1);
    for (std::size_t axis = 0; axis < 3; ++axis)
        count[rank - 1 - axis] = hsize_t(dataset.dims[axis]);
    const hsize_t memory_shape[3] = {hsize_t(dataset.dims[2]), hsize_t(dataset.dims[1]),
                                     hsize_t(dataset.dims[0])};
    Handle memory_space(H5Screate_simple(3, memory_shape, nullptr), H5Sclose);
    if (H5Sselect_hyperslab(d.space.get(), H5S_SELECT_SET, start.data(), nullptr,
                            count.data(), nullptr) < 0 ||
        H5Dread(d.dataset.get(), memory_type(type), memory_space.get(), d.space.get(),
                H5P_DEFAULT, out) < 0)
        throw Error(path, str_cat("cannot read dataset ", quoted_excerpt(name),
                                  " (truncated, damaged, or compressed with a filter "
                                  "this HDF5 library lacks)"));
}

}  // namespace

bool sniff_hdf5(std::span<const std::byte> head, std::uint64_t) {
    return head.size() >= 8 && std::memcmp(head.data(), kSignature, 8) == 0;
}

bool is_hdf5_dataset_path(const std::string& path) {
    return !split_hdf5_path(path, is_regular_file).dataset.empty();
}

Volume read_hdf5(const std::string& path, const ReadOptions& options, FileList* files) {
    const Hdf5Path where = split_hdf5_path(path, is_regular_file);
    note_read(files, where.file);
    file_size(where.file);  // a clear message for a missing file
    const Hdf5Dataset dataset =
        decode_hdf5_dataset(path, run_in_child(path, [&](std::span<std::byte> reply) {
                                inspect(path, where, reply);
                            }));

    Vec3f spacing{dataset.spacing[0], dataset.spacing[1], dataset.spacing[2]};
    // A BigDataViewer file keeps its voxel size in the XML beside it.
    if (std::optional<int> setup = bdv_full_resolution_setup(dataset.name))
        if (std::optional<BdvXml> xml = companion_bdv_xml(where.file, files))
            spacing = bdv_voxel_size(*xml, *setup).value_or(spacing);

    // The voxels are read into shared memory, which the volume then holds.
    const std::int64_t* d = dataset.dims;
    const VoxelType type = converted_type(dataset.stored);
    const std::uint64_t bytes = checked_volume_bytes(path, d[0], d[1], d[2], type);
    check_memory_budget(path, bytes, options);
    auto voxels = std::make_shared<SharedMemory>(path, std::size_t(bytes));
    run_in_child(path, [&](std::span<std::byte>) {
        read_dataset(path, where.file, dataset, type, voxels->data());
    });
    Volume volume({int(d[0]), int(d[1]), int(d[2])}, type, spacing,
                  std::span(voxels->data(), voxels->size()), voxels);
    volume.update_range();
    return volume;
}

}  // namespace volvis::io
