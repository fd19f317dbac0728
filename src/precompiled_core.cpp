// The core's per-scalar members that kickdyn's own programs would each compile (Model's constructor, both
// ZMP-derivative passes, the LQR balancer, the joint-motion estimators), for double, compiled once (CMake target
// kickdyn::precompiled_control, whose users see KICKDYN_EXTERN_CORE_DOUBLE; docs/benchmarks.md "Build and CI time").
#include "kickdyn/control/zmp_lqr_balancer.hpp"
#include "kickdyn/dynamics/zmp_derivatives.hpp"
#include "kickdyn/estimation/joint_motion_estimator.hpp"
#include "kickdyn/estimation/support_leg_joint_motion_estimator.hpp"
#include "kickdyn/model/model.hpp"

namespace kickdyn {

template class Model<double>;
KICKDYN_ZMP_DERIVATIVES_INSTANCES(, double)
template class ZmpLqrBalancer<double>;
template class JointMotionEstimator<double>;
template class SupportLegJointMotionEstimator<double>;

}  // namespace kickdyn
