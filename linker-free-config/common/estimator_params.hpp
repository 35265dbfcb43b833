// Parameters of the state estimator (control/estimator/). Types and Mini
// Cheetah defaults, namespace omnileap::config.
#pragma once

#include "common/config_types.hpp"

namespace omnileap::config {

struct EstimatorParams {
  double velocity_gain;     // per tick blend of leg-odometry velocity into the IMU prediction (0..1)
  double position_gain;     // per tick blend of leg-odometry position (0..1)
  double touchdown_force;   // N, estimated vertical foot force that marks a foot as down
  double nominal_dt;        // s, used when the time stamps are unusable
};

inline constexpr EstimatorParams kEstimator{0.2, 0.05, 20.0, 0.001};

}  // namespace omnileap::config
