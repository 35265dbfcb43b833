// Receive filters with SocketCAN CAN_RAW_FILTER semantics, built from the
// robot configuration by a pure function. SocketCanBus installs the list in
// the kernel; SlcanBus applies the same list in software (adapters forward
// everything). Layout is identical to struct can_filter (checked in
// socketcan_bus.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "drivers/can/can_frame.hpp"
#include "omnileap_config.hpp"

namespace omnileap::can {

// Flag bits of a SocketCAN can_id (linux/can.h).
inline constexpr uint32_t kEffFlag = 0x80000000u;
inline constexpr uint32_t kRtrFlag = 0x40000000u;
inline constexpr uint32_t kErrFlag = 0x20000000u;
inline constexpr uint32_t kInvFilter = 0x20000000u;  // in a filter's can_id: invert the match
// Mask for "exactly this standard data frame": id bits + EFF + RTR.
inline constexpr uint32_t kExactStdMask = kEffFlag | kRtrFlag | kStdIdMask;
inline constexpr uint32_t kExactExtMask = kEffFlag | kRtrFlag | kExtIdMask;

struct IdFilter {
  uint32_t can_id;
  uint32_t can_mask;
};

// SocketCAN-style id of a frame (id | EFF | RTR).
inline uint32_t socketId(const CanFrame& f) {
  return f.id | (f.extended ? kEffFlag : 0u) | (f.rtr ? kRtrFlag : 0u);
}

inline constexpr size_t kMaxFilters = 16;

struct FilterList {
  IdFilter filter[kMaxFilters] = {};
  size_t count = 0;
  // True: no filtering at all (SocketCAN's default receive-all). False with
  // count 0: receive no data frames (a tx-only bus).
  bool accept_all = false;

  static FilterList all() {
    FilterList l;
    l.accept_all = true;
    return l;
  }
  // False when full (the list is unchanged). Duplicates are not added twice.
  bool add(uint32_t can_id, uint32_t can_mask);
  bool addExactStd(uint32_t id) { return id <= kStdIdMask && add(id, kExactStdMask); }
  bool addExactExt(uint32_t id) { return id <= kExtIdMask && add(id | kEffFlag, kExactExtMask); }
  // SocketCAN match rule: (rx_id & mask) == (id & mask), inverted with kInvFilter;
  // a frame passes when any filter matches. Error frames are not filtered here.
  bool matches(const CanFrame& f) const;
};

// The data frames bus `bus` of the robot must receive: the actuator replies
// (standard id protocol.master_id, data[0] = motor id; present when a joint
// of can_map sits on this bus) and the IMU frames (quat/gyro/accel ids, when
// imu.bus == bus). Returns false when bus is out of range or nothing is
// expected on it (out is then empty, i.e. receives nothing).
bool buildBusFilters(const config::ActuatorProtocol& protocol, const config::CanMap& can_map,
                     const config::ImuCanParams& imu, int bus, FilterList& out);

// Same, from the compiled-in configuration.
inline bool buildBusFilters(int bus, FilterList& out) {
  return buildBusFilters(config::kProtocol, config::kCanMap, config::kImuCan, bus, out);
}

}  // namespace omnileap::can
