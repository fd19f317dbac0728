/// @file kickdyn.hpp
/// Umbrella include for users. Library headers never include it; they include exactly what they use.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/status.hpp"
// Parts register themselves below, in data-flow order.
// @trajectory
// @dynamics
#include "kickdyn/robots/nao.hpp"
// @control
