// Random numbers for Monte Carlo rendering that depend only on what they are for: a
// generator is seeded by a tuple of keys (the scene's seed, a pixel, a sample's number),
// so that a sample draws the same numbers whatever thread traces it and whatever was
// traced before.
#pragma once

#include <cstdint>

namespace volvis {

// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijection of 64-bit words whose
// outputs for neighbouring inputs look independent.
constexpr std::uint64_t mix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

// PCG32 (O'Neill 2014, XSH RR): 64 bits of state, 32 bits out per step.
class Random {
  public:
    // The generator of the keys (a, b, c), each folded in through mix64().
    constexpr Random(std::uint64_t a, std::uint64_t b, std::uint64_t c)
        : state_(mix64(mix64(mix64(a) ^ b) ^ c)) {
        next();
    }

    constexpr std::uint32_t next() {
        const std::uint64_t old = state_;
        state_ = old * 6364136223846793005ull + kIncrement;
        const auto xorshifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
        const auto rotation = std::uint32_t(old >> 59u);
        return (xorshifted >> rotation) | (xorshifted << ((32u - rotation) & 31u));
    }
    // Uniform in [0, 1): 24 random bits, every float of that spacing equally likely.
    constexpr float uniform() { return float(next() >> 8) * (1.f / 16777216.f); }

  private:
    static constexpr std::uint64_t kIncrement = 1442695040888963407ull;  // odd
    std::uint64_t state_;
};

}  // namespace volvis
