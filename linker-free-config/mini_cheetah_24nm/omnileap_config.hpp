// Configuration "mini_cheetah_24nm": the paper's enhanced Mini Cheetah
// (Yue et al., Fig. 5: torque limit |tau| = 24 N m). Same mechanics as the
// public robot; abad and hip limits raised to 24 N m, knee 26 N m (the CUHK
// Sirius USB2CAN interface's max_torque = {24, 24, 26}). The actuator
// protocol's torque range is widened to fit.
#pragma once

#include "linker-free-config/params/mini_cheetah_base.hpp"
#include "linker-free-config/params/module_params.hpp"

namespace omnileap::config {
namespace mini_cheetah_24nm {

constexpr Robot makeRobot() {
  Robot r = mini_cheetah::kRobot;
  r.name = "Mini Cheetah (enhanced, 24 N m)";
  r.limits.tau_max[kAbad] = 24.0;
  r.limits.tau_max[kHip] = 24.0;
  r.limits.tau_max[kKnee] = 26.0;
  // 24 N m at the hip needs 4 N m at the motor through the 6:1 gearbox.
  r.actuator.motor_tau_max = 4.0;
  return r;
}
inline constexpr Robot kRobot = makeRobot();

constexpr ActuatorProtocol makeProtocol() {
  ActuatorProtocol p = mini_cheetah::kProtocol;
  p.v_min = -45.0;  // the CUHK USB2CAN boards quantise velocity over +-45 rad/s
  p.v_max = 45.0;
  p.t_min = -30.0;
  p.t_max = 30.0;
  return p;
}
inline constexpr ActuatorProtocol kProtocol = makeProtocol();

}  // namespace mini_cheetah_24nm

inline constexpr const char* kConfigName = "mini_cheetah_24nm";
inline constexpr const Robot& kRobot = mini_cheetah_24nm::kRobot;
inline constexpr const SrbModel& kSrb = mini_cheetah::kSrb;
inline constexpr const TakeoffRanges& kTakeoff = mini_cheetah::kTakeoff;
inline constexpr const VmcParams& kVmc = mini_cheetah::kVmc;
inline constexpr const ActuatorProtocol& kProtocol = mini_cheetah_24nm::kProtocol;
inline constexpr const CanMap& kCanMap = mini_cheetah::kCanMap;
inline constexpr const double (&kStandJoint)[kJointsPerLeg] = mini_cheetah::kStandJoint;

}  // namespace omnileap::config
