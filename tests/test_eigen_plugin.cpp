// A user's Eigen plugin defined before kickdyn (and therefore before Eigen) is honoured.
#define EIGEN_MATRIXBASE_PLUGIN "support/eigen_plugin.hpp"

#include <catch2/catch.hpp>

#include "kickdyn/kickdyn.hpp"

TEMPLATE_TEST_CASE("a user's Eigen plugin survives the kickdyn include", "[config]", float, double) {
  const Eigen::Matrix<TestType, 3, 1> v(TestType(1), TestType(2), TestType(2));
  CHECK(v.squaredNormPlugin() == TestType(9));
}
