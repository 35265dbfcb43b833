// Configuration "mini_cheetah": the public MIT Mini Cheetah, torque limits
// 17/17/26 N m (Cheetah-Software rt_spi.cpp). The default (make CONFIG=mini_cheetah).
#pragma once

#include "linker-free-config/params/mini_cheetah_base.hpp"
#include "linker-free-config/params/module_params.hpp"

namespace omnileap::config {

inline constexpr const char* kConfigName = "mini_cheetah";
inline constexpr const Robot& kRobot = mini_cheetah::kRobot;
inline constexpr const SrbModel& kSrb = mini_cheetah::kSrb;
inline constexpr const TakeoffRanges& kTakeoff = mini_cheetah::kTakeoff;
inline constexpr const VmcParams& kVmc = mini_cheetah::kVmc;
inline constexpr const ActuatorProtocol& kProtocol = mini_cheetah::kProtocol;
inline constexpr const CanMap& kCanMap = mini_cheetah::kCanMap;
inline constexpr const double (&kStandJoint)[kJointsPerLeg] = mini_cheetah::kStandJoint;

}  // namespace omnileap::config
