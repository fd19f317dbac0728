/// @file nao_feet.hpp
/// The NAO's feet as seen from their sole frames: the sole outline polygon and the four FSR positions.
///
/// Frame: the sole frame of that foot (`l_sole` / `r_sole`), origin on the sole plane FootHeight = 45.19 mm below
/// the ankle-roll axis, x forward, y left, z up; points lie on the sole plane (z = 0) and are given as (x, y) in
/// metres. Sources (keys of docs/nao_model.md): left outline BH25 `soleShape` (= BH16 `FootShape.cpp`), FSRs
/// BH16–BH25 `leftFsrPositions` / `rightFsrPositions` (URDF5 `*Fsr*_frame` agree). The right foot is the mirror
/// image (y → −y) of the left; its outline is also traversed counter-clockwise, so the point order is reversed.
#pragma once

#include "kickdyn/config.hpp"

#include <array>
#include <cstddef>

namespace kickdyn::nao {

/// Which foot (or which side of the robot).
enum class Side { Left, Right };

inline constexpr std::size_t sole_outline_size = 20;

namespace detail {

/// Left sole outline, counter-clockwise seen from above, [m] in `l_sole` (BH25 `soleShape`, mm → m).
inline constexpr std::array<std::array<double, 2>, sole_outline_size> left_sole_outline = {{
    {{0.00897, -0.03318}},  {{0.05770, -0.03877}},  {{0.07395, -0.03729}},  {{0.08765, -0.03148}},
    {{0.09687, -0.01880}},  {{0.09942, -0.01015}},  {{0.09899, 0.00869}},   {{0.09400, 0.02418}},
    {{0.08454, 0.03610}},   {{0.06568, 0.04615}},   {{0.04991, 0.04818}},   {{0.00956, 0.03881}},
    {{-0.00842, 0.03954}},  {{-0.02199, 0.04758}},  {{-0.03125, 0.05002}},  {{-0.04905, 0.03760}},
    {{-0.05072, -0.02138}}, {{-0.04262, -0.03060}}, {{-0.03297, -0.03435}}, {{-0.00901, -0.03272}},
}};

/// Left FSRs front-left, front-right, rear-left, rear-right, [m] in `l_sole` (BH16–BH25 `leftFsrPositions`).
inline constexpr std::array<std::array<double, 2>, 4> left_fsr_positions = {{
    {{0.07025, 0.0299}}, {{0.07025, -0.0231}}, {{-0.03025, 0.0299}}, {{-0.02965, -0.0191}},
}};

template <typename Scalar>
Eigen::Matrix<Scalar, 2, 1> onSide(const std::array<double, 2>& left_point, Side side) noexcept {
  const double y = side == Side::Left ? left_point[1] : -left_point[1];
  return Eigen::Matrix<Scalar, 2, 1>(static_cast<Scalar>(left_point[0]), static_cast<Scalar>(y));
}

}  // namespace detail

/// Sole outline of one foot in its sole frame, counter-clockwise seen from above (20 points, [m]).
template <typename Scalar = double>
std::array<Eigen::Matrix<Scalar, 2, 1>, sole_outline_size> soleOutline(Side side) noexcept {
  std::array<Eigen::Matrix<Scalar, 2, 1>, sole_outline_size> outline;
  for (std::size_t i = 0; i < sole_outline_size; ++i) {
    // Mirroring reverses the orientation; walking the left outline backwards restores counter-clockwise.
    const std::size_t source = side == Side::Left ? i : sole_outline_size - 1 - i;
    outline[i] = detail::onSide<Scalar>(detail::left_sole_outline[source], side);
  }
  return outline;
}

/// The four force-sensitive resistors of a foot.
enum class Fsr { FrontLeft, FrontRight, RearLeft, RearRight };

/// Position of one FSR in its foot's sole frame, on the sole plane ([m]). Left and right are mirror images, so the
/// right foot's front-left sensor is the mirror of the left foot's front-right one.
template <typename Scalar = double>
Eigen::Matrix<Scalar, 2, 1> fsrPosition(Side side, Fsr fsr) noexcept {
  auto index = static_cast<std::size_t>(fsr);
  if (side == Side::Right) {
    index ^= 1U;  // FrontLeft <-> FrontRight, RearLeft <-> RearRight
  }
  return detail::onSide<Scalar>(detail::left_fsr_positions[index], side);
}

}  // namespace kickdyn::nao
