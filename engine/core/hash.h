#pragma once
/// Small portable hashes: the same values on every platform and build (std::hash is not), for
/// deterministic sampling, splits and cache keys.

#include <cstdint>
#include <string_view>
#include <vector>

namespace sgf {

/// SplitMix64: advances `state` and returns the next well-mixed 64-bit value.
inline std::uint64_t SplitMix64(std::uint64_t* state) {
    std::uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/// FNV-1a, 64 bit, over bytes.
inline std::uint64_t Fnv1a64(const std::uint8_t* data, std::size_t size) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 0x100000001b3ull;
    return h;
}
inline std::uint64_t Fnv1a64(std::string_view s) {
    return Fnv1a64(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}
inline std::uint64_t Fnv1a64(const std::vector<std::uint8_t>& bytes) {
    return Fnv1a64(bytes.data(), bytes.size());
}

}  // namespace sgf
