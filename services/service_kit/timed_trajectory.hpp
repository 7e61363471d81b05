#pragma once
/// The services' names for trajectory playback (splines/timed_trajectory.hpp): the world executes
/// trajectories through its dynamics (sim/dynamics), the planners predict what it executes.

#include "splines/timed_trajectory.hpp"

namespace mrnav::service_kit {

using splines::playback;
using splines::TimedTrajectory;

}  // namespace mrnav::service_kit
