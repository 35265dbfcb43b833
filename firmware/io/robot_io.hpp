// RobotIo: the firmware's side of the CAN buses. Once per tick
//   receive(tick, time)  drains every bus and decodes what arrived into
//                        SensorData (joints from the motor replies through
//                        ActuatorBusMap, IMU through ImuAssembler), the
//                        per-motor "last reply tick", the latest IMU tick
//                        and per-bus counters; a frame that does not decode
//                        is counted and dropped, never trusted;
//   send(cmd)            encodes an ActuatorCommand into the 12 command
//                        frames and sends them round-robin over the buses
//                        (abad of bus 0, 1, 2, 3, then the hips, then the
//                        knees, like the SPIne alternating its two buses),
//                        counting frames the bus refused.
// The command is sent as given: clamping and the safe state are the safety
// supervisor's job (firmware/safety/), which runs between the two.
// No heap, no exceptions, no clock: tick and time are passed in.
#pragma once

#include <cstdint>

#include "drivers/actuator/actuator_bus_map.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/imu/imu_frames.hpp"
#include "firmware/io/io_health.hpp"

namespace omnileap::fw {

struct BusIoCounters {
  uint64_t rx_frames = 0;      // frames received on this bus
  uint64_t replies = 0;        // valid motor replies decoded
  uint64_t imu_frames = 0;     // frames the IMU assembler accepted
  uint64_t malformed = 0;      // wrong DLC, bad quaternion, reply of an unknown motor: dropped
  uint64_t unknown = 0;        // frames of no known protocol (other IDs, remote, extended): ignored
  uint64_t error_frames = 0;   // error frames (bus-off, restart, ...)
  uint64_t tx_frames = 0;      // frames the bus accepted
  uint64_t tx_full = 0;        // frames refused with kTxFull
  uint64_t tx_failed = 0;      // frames refused for any other reason (down, bus-off, invalid)
};

// What one receive() saw, over all buses.
struct RxReport {
  int replies = 0;
  int imu_samples = 0;
  int malformed = 0;
  int error_frames = 0;
};

// What one send() did.
struct TxReport {
  int sent = 0;
  int tx_full = 0;
  int failed = 0;
  actuator::EncodeReport encode;  // clamped / non-finite fields (after the supervisor: expect zeros)
};

class RobotIo {
 public:
  // buses[b]: bus b (0..3 actuators, config::kImuCan.bus the IMU); an
  // unused entry may be null. The buses are owned by the caller.
  explicit RobotIo(can::CanBus* const (&buses)[kIoBuses]);

  // kMapOk unless config::kCanMap is unusable (check once at start-up).
  actuator::MapError validate() const { return map_.validate(); }

  RxReport receive(int64_t tick, double time);
  TxReport send(const ActuatorCommand& cmd);
  // One special frame (enter/exit motor mode, set zero) to one joint's motor.
  can::Status sendSpecial(int joint, actuator::SpecialCommand c);

  const SensorData& sensors() const { return sensors_; }
  const IoHealth& health() const { return health_; }
  int64_t lastReplyTick(int joint) const { return health_.last_reply_tick[joint]; }
  int64_t lastImuTick() const { return health_.last_imu_tick; }
  bool busOff(int bus) const { return health_.bus_off[bus]; }
  bool busLost(int bus) const { return health_.bus_lost[bus]; }
  // The bus's own text of its last failure ("" when none or no bus) and its
  // counters (malformed input, io errors): what the messages quote.
  const char* busError(int bus) const { return bus_[bus] ? bus_[bus]->lastError() : ""; }
  const can::BusCounters* busCounters(int bus) const { return bus_[bus] ? &bus_[bus]->counters() : nullptr; }
  const BusIoCounters& counters(int bus) const { return counters_[bus]; }
  const imu::ImuAssembler& imuAssembler() const { return imu_; }
  const actuator::ActuatorBusMap& busMap() const { return map_; }

 private:
  void handleFrame(int bus, const can::CanFrame& f, int64_t tick, RxReport& rep);
  void account(int bus, can::Status s, TxReport& rep);

  can::CanBus* bus_[kIoBuses];
  actuator::ActuatorBusMap map_;
  imu::ImuAssembler imu_;
  SensorData sensors_;
  IoHealth health_;
  BusIoCounters counters_[kIoBuses];
};

}  // namespace omnileap::fw
