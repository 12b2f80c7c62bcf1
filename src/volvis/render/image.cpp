#include "volvis/render/image.h"

#include <algorithm>
#include <cmath>

namespace volvis {

std::vector<std::uint8_t> Image::to_rgba8(Rgba background) const {
    std::vector<std::uint8_t> out(pixels_.size() * 4);
    auto quantise = [](float v) {
        return std::uint8_t(std::lround(std::clamp(v, 0.f, 1.f) * 255.f));
    };
    for (std::size_t i = 0; i < pixels_.size(); ++i) {
        const Rgba& p = pixels_[i];
        // "Over" with a premultiplied foreground and a straight background.
        float ba = background.a * (1.f - p.a);
        float a = p.a + ba;
        float r = p.r + background.r * ba, g = p.g + background.g * ba,
              b = p.b + background.b * ba;
        if (a > 0.f) r /= a, g /= a, b /= a;
        out[4 * i + 0] = quantise(r);
        out[4 * i + 1] = quantise(g);
        out[4 * i + 2] = quantise(b);
        out[4 * i + 3] = quantise(a);
    }
    return out;
}

}  // namespace volvis
