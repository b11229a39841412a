#pragma once
/// Strong id types: a segment id cannot be passed where a frame index is expected.

#include <cstdint>
#include <functional>
#include <ostream>

namespace sgf {

/// A typed integer id. `Tag` only distinguishes the types; `T` is the stored integer.
template <typename Tag, typename T = std::int64_t>
class StrongId {
public:
    using ValueType = T;
    constexpr StrongId() = default;
    constexpr explicit StrongId(T value) : value_(value) {}
    /// The raw integer.
    constexpr T value() const { return value_; }
    friend constexpr bool operator==(StrongId a, StrongId b) { return a.value_ == b.value_; }
    friend constexpr bool operator!=(StrongId a, StrongId b) { return a.value_ != b.value_; }
    friend constexpr bool operator<(StrongId a, StrongId b) { return a.value_ < b.value_; }
    friend constexpr bool operator<=(StrongId a, StrongId b) { return a.value_ <= b.value_; }
    friend constexpr bool operator>(StrongId a, StrongId b) { return a.value_ > b.value_; }
    friend constexpr bool operator>=(StrongId a, StrongId b) { return a.value_ >= b.value_; }
    friend std::ostream& operator<<(std::ostream& os, StrongId id) { return os << id.value_; }

private:
    T value_ = 0;
};

struct SegmentIdTag {};
struct NodeIdTag {};
struct InstanceIdTag {};
struct FrameIndexTag {};

using SegmentId = StrongId<SegmentIdTag>;    ///< label of a segment of the surfel map (0 = none)
using NodeId = StrongId<NodeIdTag>;          ///< node of the scene graph
using InstanceId = StrongId<InstanceIdTag>;  ///< object instance (union of segments)
using FrameIndex = StrongId<FrameIndexTag>;  ///< index of a frame in its source sequence

}  // namespace sgf

template <typename Tag, typename T>
struct std::hash<sgf::StrongId<Tag, T>> {
    std::size_t operator()(sgf::StrongId<Tag, T> id) const noexcept {
        return std::hash<T>{}(id.value());
    }
};
