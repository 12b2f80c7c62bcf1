#include "volvis/io/mrc.h"

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>

#include "volvis/io/voxel_conversion.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

constexpr std::size_t kHeaderBytes = 1024;
constexpr std::int32_t kImodStamp = 1146047817;  // "IMOD" as a 32-bit word

// The 1024-byte header, word by word in the file's byte order.
class MrcHeader {
  public:
    MrcHeader(const std::array<std::byte, kHeaderBytes>& bytes, ByteOrder order)
        : bytes_(bytes), order_(order) {}

    std::int32_t word(std::size_t index) const {
        std::uint32_t v;
        std::memcpy(&v, bytes_.data() + 4 * index, 4);
        to_native_order(std::as_writable_bytes(std::span(&v, 1)), 4, order_);
        return std::int32_t(v);
    }
    float real(std::size_t index) const {
        std::int32_t w = word(index);
        float f;
        std::memcpy(&f, &w, 4);
        return f;
    }
    ByteOrder order() const { return order_; }

  private:
    const std::array<std::byte, kHeaderBytes>& bytes_;
    ByteOrder order_;
};

// Word indices of the header fields read (MRC2014).
enum Word : std::size_t {
    kNx = 0,
    kMode = 3,
    kMx = 7,
    kCella = 10,
    kMapc = 16,
    kNsymbt = 23,
    kImodStampWord = 38,
    kImodFlags = 39,
};

bool known_mode(std::int32_t mode) {
    return mode == 0 || mode == 1 || mode == 2 || mode == 6;
}

// The machine stamp's first byte: 0x44 little-endian, 0x11 big-endian. Files without a
// stamp (old CCP4 maps, some writers) are in the order that makes the mode plausible.
ByteOrder byte_order_of(const std::array<std::byte, kHeaderBytes>& bytes) {
    auto stamp = std::uint8_t(bytes[212]);
    if (stamp == 0x44) return ByteOrder::Little;
    if (stamp == 0x11) return ByteOrder::Big;
    MrcHeader little(bytes, ByteOrder::Little);
    return known_mode(little.word(kMode)) ? ByteOrder::Little : ByteOrder::Big;
}

StoredType stored_type(const std::string& path, const MrcHeader& h) {
    switch (h.word(kMode)) {
        case 0:
            // MRC2014 bytes are signed; IMOD marks its unsigned ones with flag bit 0.
            return h.word(kImodStampWord) == kImodStamp && (h.word(kImodFlags) & 1)
                       ? StoredType::UInt8
                       : StoredType::Int8;
        case 1:
            return StoredType::Int16;
        case 2:
            return StoredType::Float32;
        case 6:
            return StoredType::UInt16;
        default:
            throw Error(path, str_cat("mode ", h.word(kMode),
                                      " is not read (modes read: 0 int8, 1 int16, "
                                      "2 float32, 6 uint16)"));
    }
}

// Which axis (0 x, 1 y, 2 z) the columns, rows and sections run along.
std::array<int, 3> axis_order(const std::string& path, const MrcHeader& h) {
    std::array<int, 3> axes{};
    bool seen[3] = {false, false, false};
    for (int i = 0; i < 3; ++i) {
        std::int32_t axis = h.word(kMapc + i);
        if (axis < 1 || axis > 3 || seen[axis - 1])
            throw Error(path, str_cat("MAPC/MAPR/MAPS ", h.word(kMapc), " ",
                                      h.word(kMapc + 1), " ", h.word(kMapc + 2),
                                      " are not an order of the axes 1, 2, 3"));
        seen[axis - 1] = true;
        axes[i] = axis - 1;
    }
    return axes;
}

Vec3f spacing_of(const MrcHeader& h) {
    float s[3];
    for (int axis = 0; axis < 3; ++axis) {
        std::int32_t samples = h.word(kMx + axis);
        float cell = h.real(kCella + axis);
        s[axis] = samples > 0 && std::isfinite(cell) && cell > 0.f ? cell / float(samples)
                                                                   : 1.f;
    }
    return {s[0], s[1], s[2]};
}

// The volume in x, y, z order of `stored`, whose columns, rows and sections run along
// `axes`.
Volume reorder_axes(const std::string& path, const Volume& stored,
                    const std::array<int, 3>& axes, const ReadOptions& options) {
    Vec3i n = stored.dims();
    std::int64_t dims[3];
    dims[axes[0]] = n.x;
    dims[axes[1]] = n.y;
    dims[axes[2]] = n.z;
    Volume volume =
        allocate_volume(path, dims[0], dims[1], dims[2], stored.type(), options);
    const std::size_t size = voxel_size(stored.type());
    const std::byte* from = stored.bytes().data();
    std::byte* to = volume.bytes().data();
    int at[3];
    for (at[2] = 0; at[2] < n.z; ++at[2])
        for (at[1] = 0; at[1] < n.y; ++at[1])
            for (at[0] = 0; at[0] < n.x; ++at[0]) {
                int xyz[3];
                for (int i = 0; i < 3; ++i) xyz[axes[i]] = at[i];
                std::memcpy(to + volume.index(xyz[0], xyz[1], xyz[2]) * size,
                            from + stored.index(at[0], at[1], at[2]) * size, size);
            }
    volume.update_range();
    return volume;
}

}  // namespace

bool sniff_mrc(std::span<const std::byte> head, std::uint64_t) {
    return head.size() >= 212 && std::memcmp(head.data() + 208, "MAP ", 4) == 0;
}

Volume read_mrc(const std::string& path, const ReadOptions& options, FileList* files) {
    note_read(files, path);
    std::uint64_t size = file_size(path);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open");
    std::array<std::byte, kHeaderBytes> bytes{};
    if (size < kHeaderBytes ||
        !in.read(reinterpret_cast<char*>(bytes.data()), kHeaderBytes))
        throw Error(path, str_cat("truncated: an MRC header is ", kHeaderBytes,
                                  " bytes, the file has ", size));
    MrcHeader h(bytes, byte_order_of(bytes));
    StoredType type = stored_type(path, h);
    std::array<int, 3> axes = axis_order(path, h);
    std::int64_t nx = h.word(kNx), ny = h.word(kNx + 1), nz = h.word(kNx + 2);
    std::int64_t extended = h.word(kNsymbt);
    if (extended < 0 || std::uint64_t(extended) > size - kHeaderBytes)
        throw Error(path, str_cat("extended header of ", extended,
                                  " bytes (NSYMBT) does not fit in the file of ", size,
                                  " bytes"));
    // Checked as float32, the widest type kept, so that no byte count below overflows.
    const std::uint64_t voxels =
        checked_volume_bytes(path, nx, ny, nz, VoxelType::Float32) / 4;
    std::uint64_t data_start = kHeaderBytes + std::uint64_t(extended);
    locate_voxel_data(path, size - data_start, 0, voxels * stored_size(type));

    const bool reordered = axes != std::array<int, 3>{0, 1, 2};
    if (reordered)  // the stored order and the volume are held at once
        check_memory_budget(path, 2 * voxels * voxel_size(converted_type(type)), options);
    Volume stored = allocate_volume(path, nx, ny, nz, converted_type(type), options);
    in.seekg(std::streamoff(data_start));
    read_stored_voxels(in, path, stored, type, h.order());
    Volume volume =
        reordered ? reorder_axes(path, stored, axes, options) : std::move(stored);
    volume.set_spacing(spacing_of(h));
    return volume;
}

}  // namespace volvis::io
