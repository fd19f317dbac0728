/// @file test_subset.hpp
/// The sanitizer build's share of the slowest brute-force cases. ASan + UBSan make the engine's kick grid and its
/// sole-distance sampling 15–20× slower than in Release (about 3 minutes of the CI's sanitizer run for the two
/// heaviest cases), so ctest's `sanitize` preset sets KICKDYN_TEST_SUBSET=1 (CMakePresets.json) and those cases run
/// one kick foot there; the other is the mirror image, and every other build (the README's, the NAO ones) runs both.
/// The random-sample cases next in line take a leading part of their samples there (the same code paths, fewer
/// inputs): the spline farthest-point search (250 of 1000 splines), the Bezier tangent search (150 of 300 curves) and
/// the LQR balancer's convergence (3 of 10 robots).
#pragma once

#include <cstdlib>
#include <cstring>

namespace kickdyn::test {

/// True when KICKDYN_TEST_SUBSET is set to anything but "" or "0".
inline bool subsetRun() noexcept {
  const char* value = std::getenv("KICKDYN_TEST_SUBSET");
  return value != nullptr && *value != '\0' && std::strcmp(value, "0") != 0;
}

}  // namespace kickdyn::test
