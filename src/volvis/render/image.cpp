#include "volvis/render/image.h"

#include <cstddef>

namespace volvis {

namespace {

// std::lround(std::clamp(v, 0.f, 1.f) * 255.f), NaN giving 0, in operations that
// vectorise: for x in [0, 255], lround(x) is trunc(x) plus one if the exact fraction
// x - trunc(x) is at least 0.5 (checked against lround for every float in [0, 255]).
// Clamping after the scaling gives the same x, as scaling is monotonic.
inline std::uint8_t quantise(float v) {
    float x = v * 255.f;
    x = x > 0.f ? x : 0.f;  // NaN too
    x = x < 255.f ? x : 255.f;
    int t = int(x);
    return std::uint8_t(t + int(x - float(t) >= 0.5f));
}

// image.cpp is compiled with -fno-trapping-math (CMakeLists.txt), without which GCC keeps
// this loop scalar; the results are the same.
void convert(const Rgba* __restrict pixels, std::size_t count, Rgba background,
             std::uint8_t* __restrict out) {
    for (std::size_t i = 0; i < count; ++i) {
        const Rgba p = pixels[i];
        // "Over" with a premultiplied foreground and a straight background.
        float ba = background.a * (1.f - p.a);
        float a = p.a + ba;
        float r = p.r + background.r * ba, g = p.g + background.g * ba,
              b = p.b + background.b * ba;
        float d = a > 0.f ? a : 1.f;  // straight colour where there is any opacity
        out[4 * i + 0] = quantise(r / d);
        out[4 * i + 1] = quantise(g / d);
        out[4 * i + 2] = quantise(b / d);
        out[4 * i + 3] = quantise(a);
    }
}

}  // namespace

std::vector<std::uint8_t> Image::to_rgba8(Rgba background) const {
    std::vector<std::uint8_t> out(pixels_.size() * 4);
    convert(pixels_.data(), pixels_.size(), background, out.data());
    return out;
}

}  // namespace volvis
