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
#include "kickdyn/robots/nao.hpp"
// @control
