// The per-cycle calls of the control part allocate nothing: finite-horizon gain, preview update (both variants, also
// past the end of the plan), LQR balancer cycle, and the derivative adapter on 2×n fixed-row and dynamic matrices.
#include "support/no_allocation.hpp"

#include <catch2/catch.hpp>

#include "kickdyn/control/finite_horizon_lqr.hpp"
#include "kickdyn/control/preview_controller.hpp"
#include "kickdyn/control/support_leg_zmp_derivatives.hpp"
#include "kickdyn/control/zmp_lqr_balancer.hpp"

using kickdyn::Status;

TEMPLATE_TEST_CASE("control cycle calls do not allocate", "[control][allocation]", float, double) {
  using Scalar = TestType;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  kickdyn::PreviewParameters<Scalar> parameters;
  parameters.preview_steps = 100;
  kickdyn::PreviewController<Scalar> preview(parameters);
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> plan = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>::Zero(2, 150);
  plan.rightCols(100).setConstant(Scalar(0.05));
  kickdyn::PreviewStep<Scalar> previewStep;

  kickdyn::ZmpLqrBalancer<Scalar> balancer(kickdyn::ZmpLqrBalancerParameters<Scalar>{});
  kickdyn::SupportLegZmpDerivatives<Scalar> derivatives;
  derivatives.hip_pitch << Scalar(0.1), Scalar(0.001), Scalar(-0.002), Scalar(0.02), Scalar(0), Scalar(-0.0004);
  derivatives.ankle_pitch << Scalar(-0.15), Scalar(0), Scalar(0.003), Scalar(-0.01), Scalar(0), Scalar(0.0002);
  derivatives.hip_roll << Scalar(0.01), Scalar(0), Scalar(-0.0002), Scalar(0.1), Scalar(0.001), Scalar(-0.002);
  derivatives.ankle_roll << Scalar(-0.02), Scalar(0), Scalar(0.0004), Scalar(-0.12), Scalar(0), Scalar(0.0025);
  kickdyn::ZmpLqrBalancerStep<Scalar> balancerStep;

  kickdyn::FiniteHorizonLqr<Scalar, 6, 2> lqr;
  Eigen::Matrix<Scalar, 2, 6> gain;

  const Eigen::Matrix<Scalar, 2, Eigen::Dynamic> fixedRows = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>::Ones(2, 20);
  const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> dynamic =
      Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>::Ones(2, 20);
  kickdyn::SupportLegJointColumns columns;
  columns.hip_pitch = 3;
  columns.ankle_pitch = 5;
  columns.hip_roll = 2;
  columns.ankle_roll = 6;

  kickdyn::test::NoAllocationScope scope;
  for (Eigen::Index k = 0; k < 200; ++k) {
    REQUIRE(preview.update(plan, k, previewStep) == Status::Ok);
    REQUIRE(preview.update(plan.leftCols(120), k, Vector2(Scalar(0.01), Scalar(0)), previewStep) == Status::Ok);
  }
  for (int cycle = 0; cycle < 5; ++cycle) {
    REQUIRE(balancer.update(derivatives, Vector2(Scalar(0.01), Scalar(-0.01)), Vector2::Zero(), balancerStep) ==
            Status::Ok);
  }
  REQUIRE(lqr.computeGain(balancer.A(), balancer.B(), balancer.Q(), balancer.R(), 100, gain) == Status::Ok);
  REQUIRE(kickdyn::extractSupportLegZmpDerivatives<Scalar>(fixedRows, fixedRows, fixedRows, columns, derivatives) ==
          Status::Ok);
  REQUIRE(kickdyn::extractSupportLegZmpDerivatives<Scalar>(dynamic, dynamic, dynamic, columns, derivatives) ==
          Status::Ok);
  CHECK(scope.violations() == 0);
}
