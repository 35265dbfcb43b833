// The robot's buses: one SocketCAN interface or one SLCAN adapter per bus
// (0..3 the actuators, 4 the IMU), opened at start-up into static storage.
// A bus that cannot be opened ends the program (exit 1, naming it); a bus
// left out of the list gets a warning, since its motors or IMU will not answer.
#pragma once

#include "drivers/can/can_bus.hpp"
#include "firmware/app/log_ring.hpp"
#include "firmware/io/io_health.hpp"
#include "firmware/main/options.hpp"

namespace omnileap::fwmain {

struct HwBuses {
  can::CanBus* buses[fw::kIoBuses] = {};             // null: no interface for that bus
  const char* names[fw::kLogBusNames] = {};          // for the candump log
};

// Call once.
void openHardwareBuses(const fwrt::Cli& cli, const RobotOptions& o, HwBuses& out);

}  // namespace omnileap::fwmain
