/// @file kickdyn.hpp
/// Umbrella include for users. Library headers never include it; they include exactly what they use.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/status.hpp"
// Parts register themselves below, in data-flow order.
// @trajectory
#include "kickdyn/trajectory/bezier.hpp"
#include "kickdyn/trajectory/clamped_bspline.hpp"
#include "kickdyn/trajectory/centripetal_timing.hpp"
#include "kickdyn/trajectory/spline_reach.hpp"
#include "kickdyn/kick/kick_request.hpp"
#include "kickdyn/kick/kick_geometry.hpp"
#include "kickdyn/kick/kick_foot_trajectory.hpp"
#include "kickdyn/robots/nao_kick_geometry.hpp"
// @dynamics
#include "kickdyn/spatial/motion.hpp"
#include "kickdyn/spatial/force.hpp"
#include "kickdyn/spatial/inertia.hpp"
#include "kickdyn/spatial/transform.hpp"
#include "kickdyn/spatial/sin_cos.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/kinematics/com.hpp"
#include "kickdyn/dynamics/ground_wrench.hpp"
#include "kickdyn/dynamics/zmp.hpp"
#include "kickdyn/dynamics/zmp_derivatives.hpp"
#include "kickdyn/robots/nao.hpp"
// @control
#include "kickdyn/control/dare.hpp"
#include "kickdyn/control/finite_horizon_lqr.hpp"
#include "kickdyn/control/support_leg_zmp_derivatives.hpp"
#include "kickdyn/control/zmp_lqr_balancer.hpp"
#include "kickdyn/control/cart_table_model.hpp"
#include "kickdyn/control/preview_controller.hpp"
// @kinematics
#include "kickdyn/kinematics/nao_leg_ik.hpp"
#include "kickdyn/kinematics/com_jacobian.hpp"
#include "kickdyn/kinematics/com_ik.hpp"
// @engine
#include "kickdyn/engine/kick_strength.hpp"
#include "kickdyn/engine/support_polygon.hpp"
#include "kickdyn/engine/engine_config.hpp"
#include "kickdyn/engine/kick_engine.hpp"
#include "kickdyn/engine/simulated_plant.hpp"
#include "kickdyn/engine/kick_run.hpp"
