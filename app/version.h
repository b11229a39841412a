#pragma once
/// The version printed by `sgfusion --version`.

namespace sgf::app {

inline constexpr const char* kVersion = "0.1.0";

}  // namespace sgf::app
