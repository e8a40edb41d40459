// Degrees exist only at the edges (files, command line, reports); these
// convert there.
#pragma once

#include <numbers>

namespace eocal::geo {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace eocal::geo
