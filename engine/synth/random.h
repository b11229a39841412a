#pragma once
/// A small deterministic random generator (xoshiro256**, seeded by splitmix64). Unlike the
/// std distributions, its output is the same with every compiler and library, which the
/// generator's byte-identical output needs.

#include <cmath>
#include <cstdint>

namespace sgf::synth {

class Rng {
public:
    explicit Rng(std::uint64_t seed) {
        for (auto& s : state_) s = SplitMix(seed);
    }
    /// A stream for a sub-task (e.g. one object), independent of how much the parent drew.
    Rng Fork(std::uint64_t salt) const { return Rng(state_[0] ^ (salt * 0x9E3779B97F4A7C15ull)); }

    std::uint64_t NextU64() {
        const std::uint64_t result = Rotl(state_[1] * 5, 7) * 9;
        const std::uint64_t t = state_[1] << 17;
        state_[2] ^= state_[0];
        state_[3] ^= state_[1];
        state_[1] ^= state_[2];
        state_[0] ^= state_[3];
        state_[2] ^= t;
        state_[3] = Rotl(state_[3], 45);
        return result;
    }
    /// Uniform in [0, 1).
    double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
    /// Uniform in [lo, hi).
    double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
    float UniformF(float lo, float hi) { return static_cast<float>(Uniform(lo, hi)); }
    /// Uniform integer in [lo, hi] (inclusive).
    int UniformInt(int lo, int hi) {
        return lo + static_cast<int>(NextU64() % static_cast<std::uint64_t>(hi - lo + 1));
    }
    /// True with probability p.
    bool Bernoulli(double p) { return Uniform() < p; }
    /// Standard normal (Box-Muller; std::log/std::cos are IEEE-exact enough on one platform).
    double Normal() {
        const double u1 = 1.0 - Uniform();
        const double u2 = Uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    }
    double Normal(double mean, double sigma) { return mean + sigma * Normal(); }

private:
    static std::uint64_t SplitMix(std::uint64_t& x) {
        std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    std::uint64_t state_[4] = {};
};

}  // namespace sgf::synth
