#include "describe.hpp"

#include "drivers/actuator/actuator_bus_map.hpp"
#include "omnileap_config.hpp"

namespace omnileap::fwtool {

std::string describeSafe(const fw::FirmwareApp& app) {
  const fw::SafetySupervisor& s = app.supervisor();
  std::string c = std::string(fw::faultName(s.firstCause()));
  if (app.controller().status().phase == jump::Phase::kSafe)
    c += std::string(" (controller: ") + jump::toString(app.controller().status().safe_reason) + ")";
  if (s.faultJoint() >= 0) c += std::string(" (joint ") + actuator::jointName(s.faultJoint()) + ")";
  if (s.faultBus() >= 0) c += " (bus " + std::to_string(s.faultBus()) + ")";
  c += " at tick " + std::to_string(s.safeSinceTick());
  return c;
}

std::string startupFailure(const fw::FirmwareApp& app) {
  std::string m = "start-up failed at tick " + std::to_string(app.tickIndex()) + ": " + app.startup().faultText();
  if (app.io().lastImuTick() < 0) m += "; no IMU sample ever arrived on bus " + std::to_string(config::kImuCan.bus);
  return m;
}

}  // namespace omnileap::fwtool
