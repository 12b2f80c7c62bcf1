// volvis_write_phantom N FILE: writes the n^3 uint8 phantom of bench/out_of_core.sh to
// FILE, headerless, x fastest, slice by slice, so that a volume of any size is written
// in a few MB of memory. Over p in [-1, 1]^3 (the voxel centres spanning it) the phantom
// is a head of nested shells: air (0) beyond radius 0.9, soft tissue (60) down to 0.8,
// bone (200) down to 0.7, and within it brain rising from 80 at the bottom to 120 at the
// top, with a dense inclusion (255) of radius 0.1 at (0.3, 0.2, 0.1). It is analytic,
// the same on every machine, and cheap enough that the disk sets the writing speed.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

// Where voxel i of n lies on [-1, 1].
float coordinate(int i, int n) {
    return n > 1 ? 2.f * float(i) / float(n - 1) - 1.f : 0.f;
}

int fail(const std::string& path, const std::string& problem) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), problem.c_str());
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: volvis_write_phantom N FILE\n");
        return 2;
    }
    const std::string path = argv[2];
    char* end = nullptr;
    const long parsed = std::strtol(argv[1], &end, 10);
    if (*end != '\0' || parsed < 1 || parsed > 65535)
        return fail(argv[1], "is not a size from 1 to 65535");
    const int n = int(parsed);
    std::error_code ec;
    if (std::filesystem::exists(path, ec))
        return fail(path, "exists; nothing was written");
    std::FILE* out = std::fopen(path.c_str(), "wb");
    if (!out) return fail(path, "cannot be created");

    // The squared distances in a slice's plane from the axis and from the inclusion's,
    // the same for every slice.
    const std::size_t slice_voxels = std::size_t(n) * std::size_t(n);
    std::vector<float> axis(slice_voxels), inclusion(slice_voxels);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const float px = coordinate(x, n), py = coordinate(y, n);
            const std::size_t i = std::size_t(y) * std::size_t(n) + std::size_t(x);
            axis[i] = px * px + py * py;
            inclusion[i] = (px - 0.3f) * (px - 0.3f) + (py - 0.2f) * (py - 0.2f);
        }
    std::vector<std::uint8_t> slice(slice_voxels);
    for (int z = 0; z < n; ++z) {
        const float pz = coordinate(z, n), z2 = pz * pz;
        const float zi2 = (pz - 0.1f) * (pz - 0.1f);
        const std::uint8_t brain = std::uint8_t(100.f + 20.f * pz + 0.5f);
        for (std::size_t i = 0; i < slice_voxels; ++i) {
            const float r2 = axis[i] + z2;
            std::uint8_t v = r2 > 0.81f ? 0 : r2 > 0.64f ? 60 : r2 > 0.49f ? 200 : brain;
            if (inclusion[i] + zi2 <= 0.01f) v = 255;
            slice[i] = v;
        }
        if (std::fwrite(slice.data(), 1, slice.size(), out) != slice.size()) {
            std::fclose(out);
            std::filesystem::remove(path, ec);
            return fail(path, "could not be written (disk full?); removed");
        }
    }
    if (std::fclose(out) != 0) {
        std::filesystem::remove(path, ec);
        return fail(path, "could not be written (disk full?); removed");
    }
    return 0;
}
