#pragma once
/// @file
/// Counter-based random streams. Every random choice of the genetic solver comes from a stream
/// whose seed is derived from the master seed and the *position* of the choice (intermediate goal,
/// generation, individual), never from an engine shared between threads. So the choices do not
/// depend on which thread makes them, and results are bit-identical for any thread count.
#include <cmath>
#include <cstdint>

namespace hgaplan {

/// The splitmix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/// Seed of the stream at position (a, b, c, d) under `master`: a chain of mixes, so neighbouring
/// positions give unrelated streams.
constexpr std::uint64_t derive_seed(std::uint64_t master, std::uint64_t a, std::uint64_t b = 0,
                                    std::uint64_t c = 0, std::uint64_t d = 0) {
    constexpr std::uint64_t golden = 0x9e3779b97f4a7c15ULL;
    std::uint64_t h = splitmix64_mix(master + golden);
    h = splitmix64_mix(h ^ (a + golden));
    h = splitmix64_mix(h ^ (b + 2 * golden));
    h = splitmix64_mix(h ^ (c + 3 * golden));
    h = splitmix64_mix(h ^ (d + 4 * golden));
    return h;
}

/// A small sequential generator (splitmix64). Cheap to create: make one per task.
/// Thread safety: none (one stream per task).
class Rng {
public:
    explicit Rng(std::uint64_t seed) : state_(seed) {}

    std::uint64_t next() {
        state_ += 0x9e3779b97f4a7c15ULL;
        return splitmix64_mix(state_);
    }
    /// Uniform in [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    /// Uniform in [lo, hi].
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    /// True with probability p.
    bool bernoulli(double p) { return uniform() < p; }
    /// Uniform integer in [0, n), 1 <= n < 2^32 (Lemire's multiply-shift on 32 bits; the bias,
    /// at most n / 2^32, is negligible for population sizes).
    std::uint32_t below(std::uint32_t n) {
        return static_cast<std::uint32_t>(((next() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
    }
    /// Standard normal (Box-Muller). Written out rather than std::normal_distribution, whose
    /// algorithm differs between standard libraries.
    double normal() {
        double u1 = uniform();
        while (u1 <= 0.0) u1 = uniform();
        const double u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586476925 * u2);
    }

private:
    std::uint64_t state_;
};

}  // namespace hgaplan
