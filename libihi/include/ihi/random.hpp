#pragma once
/// @file random.hpp  The one seeded generator of ihi: splitmix64 (Steele, Lea & Flood 2014,
/// "Fast splittable pseudorandom number generators", OOPSLA), used as a counter-based hash so
/// that a draw is a function of its keys only (seed, case, cell, event...), the same on every
/// machine, thread, shard and order. Standard library only.
#include <cmath>
#include <cstdint>

namespace ihi::random {

/// splitmix64's output for the counter z: (z + golden gamma) through the finaliser.
constexpr std::uint64_t splitmix64(std::uint64_t z) noexcept {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/// A stream: the n-th draw is splitmix64(state0 + n gamma).
struct splitmix64_stream {
    std::uint64_t state;
    std::uint64_t next() noexcept {
        const std::uint64_t z = state;
        state += 0x9e3779b97f4a7c15ull;
        return splitmix64(z);
    }
    /// Uniform on [0, 1) with 53 random bits.
    double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

/// Uniform on (0, 1) from 64 bits: 53 of them, never 0 (for a logarithm).
constexpr double open_unit(std::uint64_t bits) noexcept { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

/// A standard normal draw, deterministic in (seed, n): Box-Muller (cosine branch) on the
/// counters 2n and 2n + 1 of the seed.
inline double standard_normal(std::uint64_t seed, std::uint64_t n) noexcept {
    const std::uint64_t a = splitmix64(seed * 0x100000001b3ull ^ (2 * n)),
                        b = splitmix64(seed * 0x100000001b3ull ^ (2 * n + 1));
    const double u1 = open_unit(a);
    const double u2 = static_cast<double>(b >> 11) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

}  // namespace ihi::random
