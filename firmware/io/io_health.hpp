// What the firmware knows about its links after one receive: the snapshot
// RobotIo hands to the safety supervisor and the start-up sequence. Plain
// data, so the supervisor can be tested without any bus.
#pragma once

#include <cstdint>

#include "interface/robot_io.hpp"
#include "omnileap_config.hpp"

namespace omnileap::fw {

// 4 actuator buses + the IMU bus (config::kImuCan.bus; == 4 on the Mini
// Cheetah config, a separate IMU-only bus). An IMU on a motor bus simply
// leaves index 4 unused.
inline constexpr int kIoBuses = config::kNumCanBuses + 1;

struct IoHealth {
  int64_t tick = 0;                      // the tick of the receive this describes
  int64_t last_reply_tick[kNumJoints];   // tick a valid reply of joint j was last decoded, -1 never
  int64_t last_imu_tick = -1;            // tick the last complete IMU sample was assembled, -1 never
  ImuSample imu;                         // that sample
  bool bus_off[kIoBuses];                // latched from a bus-off error frame / bus state until a restart
  // The bus itself is gone: its adapter vanished or hung up (a closed pty,
  // a USB-CAN adapter unplugged), the interface stopped, or a send said the
  // network is down. Latched: a vanished device is not reopened.
  bool bus_lost[kIoBuses];
  IoHealth() {
    for (int64_t& t : last_reply_tick) t = -1;
    for (bool& b : bus_off) b = false;
    for (bool& b : bus_lost) b = false;
  }
};

}  // namespace omnileap::fw
