/// @file cart_table_model.hpp
/// The discrete cart-table model of one horizontal axis: COM on a plane of constant height, jerk as input.
///
/// State x = (c, ċ, c̈) [m, m/s, m/s²], input u = c⃛ [m/s³] held over one period Δt [s], output the ZMP
/// p = c − (z_c/g)·c̈ [m] (Wenk & Röfer 2014, eq. (17); Kajita et al. 2003). Any consistent unit system
/// works (mm/ms with g = 9.81e-3 mm/ms² gives the same motion, scaled).
#pragma once

#include "kickdyn/config.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

namespace kickdyn {

template <typename Scalar>
class CartTableModel {
 public:
  using StateMatrix = Eigen::Matrix<Scalar, 3, 3>;
  using InputVector = Eigen::Matrix<Scalar, 3, 1>;
  using OutputRow = Eigen::Matrix<Scalar, 1, 3>;

  /// Throws std::invalid_argument naming the bad value unless Δt, z_c and g are finite and positive.
  CartTableModel(Scalar dt, Scalar com_height, Scalar gravity) : dt_(dt), comHeight_(com_height), gravity_(gravity) {
    const std::string problem = describeInvalid(dt, com_height, gravity);
    if (!problem.empty()) {
      throw std::invalid_argument("CartTableModel: " + problem);
    }
    // Exact discretisation of c⃛ = u with u held over Δt (Kajita et al. 2003, discrete cart-table system).
    A_ << Scalar(1), dt, dt * dt / Scalar(2), Scalar(0), Scalar(1), dt, Scalar(0), Scalar(0), Scalar(1);
    B_ << dt * dt * dt / Scalar(6), dt * dt / Scalar(2), dt;
    C_ << Scalar(1), Scalar(0), -com_height / gravity;  // Wenk & Röfer 2014, eq. (17)
  }

  /// Empty when the parameters are usable, otherwise a message naming the first bad one.
  static std::string describeInvalid(Scalar dt, Scalar com_height, Scalar gravity) {
    const auto bad = [](Scalar value) { return !(isFinite(value) && value > Scalar(0)); };
    std::ostringstream message;
    if (bad(dt)) {
      message << "dt = " << dt << " must be finite and positive";
    } else if (bad(com_height)) {
      message << "com_height (z_c) = " << com_height << " must be finite and positive";
    } else if (bad(gravity)) {
      message << "gravity (g) = " << gravity << " must be finite and positive";
    }
    return message.str();
  }

  const StateMatrix& A() const noexcept { return A_; }
  const InputVector& B() const noexcept { return B_; }
  const OutputRow& C() const noexcept { return C_; }
  Scalar dt() const noexcept { return dt_; }
  Scalar comHeight() const noexcept { return comHeight_; }
  Scalar gravity() const noexcept { return gravity_; }

 private:
  Scalar dt_;
  Scalar comHeight_;
  Scalar gravity_;
  StateMatrix A_;
  InputVector B_;
  OutputRow C_;
};

}  // namespace kickdyn
