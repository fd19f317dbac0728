// The core's per-scalar members that every test program with a model compiles otherwise (Model's constructor, both
// ZMP-derivative passes, the LQR balancer, the joint-motion estimators), float and double, compiled once for the test
// programs (CMake target kickdyn_test_control, which gives its users KICKDYN_EXTERN_CORE_DOUBLE/_FLOAT).
// support/no_allocation.hpp comes first, as in every file of the programs that link it, so that Eigen's inline
// functions are the same in all of them (EIGEN_RUNTIME_NO_MALLOC, eigen_assert).
#include "support/no_allocation.hpp"

#include "kickdyn/control/zmp_lqr_balancer.hpp"
#include "kickdyn/dynamics/zmp_derivatives.hpp"
#include "kickdyn/estimation/joint_motion_estimator.hpp"
#include "kickdyn/estimation/support_leg_joint_motion_estimator.hpp"
#include "kickdyn/model/model.hpp"

namespace kickdyn {

template class Model<double>;
template class Model<float>;
KICKDYN_ZMP_DERIVATIVES_INSTANCES(, double)
KICKDYN_ZMP_DERIVATIVES_INSTANCES(, float)
template class ZmpLqrBalancer<double>;
template class ZmpLqrBalancer<float>;
template class JointMotionEstimator<double>;
template class JointMotionEstimator<float>;
template class SupportLegJointMotionEstimator<double>;
template class SupportLegJointMotionEstimator<float>;

}  // namespace kickdyn
