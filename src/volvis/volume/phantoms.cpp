#include "volvis/volume/phantoms.h"

#include <charconv>
#include <cmath>
#include <numbers>

#include "volvis/util/error.h"
#include "volvis/volume/ct_phantom.h"

namespace volvis {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// Position in [-1, 1]^3 of voxel i of an n-voxel axis.
float grid_coordinate(int i, int n) { return -1.f + 2.f * float(i) / float(n - 1); }

template <typename Field>
Volume sample_field(int n, Field field) {
    Volume volume({n, n, n}, VoxelType::Float32);
    float* out = volume.data<float>();
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                out[volume.index(x, y, z)] = field(Vec3f(
                    grid_coordinate(x, n), grid_coordinate(y, n), grid_coordinate(z, n)));
    volume.update_range();
    return volume;
}

struct Ellipsoid {
    float a, b, c;     // half axes along x, y, z (before rotation)
    float x0, y0, z0;  // centre
    float phi;         // rotation about z, in degrees
    float density;     // added inside the ellipsoid
};

// Kak & Slaney's table for the 3D head phantom.
constexpr Ellipsoid kSheppLogan[] = {
    {0.6900f, 0.920f, 0.900f, 0.000f, 0.000f, 0.000f, 0.f, 2.00f},
    {0.6624f, 0.874f, 0.880f, 0.000f, 0.000f, 0.000f, 0.f, -0.98f},
    {0.4100f, 0.160f, 0.210f, -0.220f, 0.000f, -0.250f, 108.f, -0.02f},
    {0.3100f, 0.110f, 0.220f, 0.220f, 0.000f, -0.250f, 72.f, -0.02f},
    {0.2100f, 0.250f, 0.500f, 0.000f, 0.350f, -0.250f, 0.f, 0.02f},
    {0.0460f, 0.046f, 0.046f, 0.000f, 0.100f, -0.250f, 0.f, 0.02f},
    {0.0460f, 0.023f, 0.020f, -0.080f, -0.650f, -0.250f, 0.f, 0.01f},
    {0.0460f, 0.023f, 0.020f, 0.060f, -0.650f, -0.250f, 90.f, 0.01f},
    {0.0560f, 0.040f, 0.100f, 0.060f, -0.105f, 0.625f, 90.f, 0.02f},
    {0.0560f, 0.056f, 0.100f, 0.000f, 0.100f, 0.625f, 0.f, -0.02f},
};

int parse_size(std::string_view spec, std::string_view text) {
    int n = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
    if (ec != std::errc() || end != text.data() + text.size() || n < 2 || n > 1024)
        throw Error(spec, str_cat("size '", text, "' must be an integer from 2 to 1024"));
    return n;
}

}  // namespace

constexpr float kMarschnerLobbFm = 6.f, kMarschnerLobbAlpha = 0.25f;

float marschner_lobb(Vec3f p) {
    constexpr float kFm = kMarschnerLobbFm, kAlpha = kMarschnerLobbAlpha;
    float r = std::sqrt(p.x * p.x + p.y * p.y);
    float rho_r = std::cos(2.f * kPi * kFm * std::cos(kPi * r / 2.f));
    return (1.f - std::sin(kPi * p.z / 2.f) + kAlpha * (1.f + rho_r)) /
           (2.f * (1.f + kAlpha));
}

// d rho_r / dr = sin(2 pi fM cos(pi r / 2)) 2 pi fM (pi / 2) sin(pi r / 2), and
// dr / dx = x / r.
Vec3f marschner_lobb_gradient(Vec3f p) {
    constexpr float kFm = kMarschnerLobbFm, kAlpha = kMarschnerLobbAlpha;
    const float scale = 1.f / (2.f * (1.f + kAlpha));
    const float r = std::sqrt(p.x * p.x + p.y * p.y);
    const float along_z = -kPi / 2.f * std::cos(kPi * p.z / 2.f) * scale;
    if (r == 0.f) return {0.f, 0.f, along_z};
    const float d_rho_r = std::sin(2.f * kPi * kFm * std::cos(kPi * r / 2.f)) * 2.f *
                          kPi * kFm * (kPi / 2.f) * std::sin(kPi * r / 2.f);
    const float radial = kAlpha * d_rho_r * scale / r;
    return {radial * p.x, radial * p.y, along_z};
}

Volume make_marschner_lobb(int n) { return sample_field(n, marschner_lobb); }

Volume make_sphere(int n) {
    float c = float(n - 1) / 2.f;
    // grid_coordinate maps voxel i to -1 + 2i/(n-1); undo it to get voxel units.
    return sample_field(n, [c](Vec3f p) { return length(p * c); });
}

float shepp_logan(Vec3f p) {
    float density = 0.f;
    for (const Ellipsoid& e : kSheppLogan) {
        float phi = e.phi * kPi / 180.f;
        float cs = std::cos(phi), sn = std::sin(phi);
        float dx = p.x - e.x0, dy = p.y - e.y0, dz = p.z - e.z0;
        float u = (cs * dx + sn * dy) / e.a;
        float v = (-sn * dx + cs * dy) / e.b;
        float w = dz / e.c;
        if (u * u + v * v + w * w <= 1.f) density += e.density;
    }
    return density;
}

Volume make_shepp_logan(int n) { return sample_field(n, shepp_logan); }

std::optional<Volume> make_builtin(std::string_view spec) {
    constexpr std::string_view kPrefix = "builtin:";
    if (!spec.starts_with(kPrefix)) return std::nullopt;
    std::string_view rest = spec.substr(kPrefix.size());
    std::string_view name = rest.substr(0, rest.find(':'));
    std::optional<int> n;
    if (name.size() < rest.size()) n = parse_size(spec, rest.substr(name.size() + 1));
    if (name == "marschner-lobb") return make_marschner_lobb(n.value_or(41));
    if (name == "sphere") return make_sphere(n.value_or(64));
    if (name == "shepp-logan") return make_shepp_logan(n.value_or(128));
    if (name == "ct-like") return make_ct_like(n.value_or(256));
    if (name == "ct-like-noisy") {
        const int size = n.value_or(256);
        return make_ct_like(size, size > 256, kCtLikeBodyNoise);
    }
    throw Error(spec,
                "unknown built-in volume (known: marschner-lobb, sphere, shepp-logan, "
                "ct-like, ct-like-noisy)");
}

}  // namespace volvis
