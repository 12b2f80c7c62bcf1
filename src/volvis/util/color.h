// Colours as floats in [0, 1].
#pragma once

namespace volvis {

struct Rgb {
    float r = 0.f, g = 0.f, b = 0.f;
    constexpr bool operator==(const Rgb&) const = default;
};

// Straight (not premultiplied) colour with opacity.
struct Rgba {
    float r = 0.f, g = 0.f, b = 0.f, a = 0.f;
    constexpr Rgb rgb() const { return {r, g, b}; }
    constexpr bool operator==(const Rgba&) const = default;
};

}  // namespace volvis
