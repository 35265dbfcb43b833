#include "firmware/io/robot_io.hpp"

#include <cmath>

#include "drivers/can/can_error.hpp"

namespace omnileap::fw {

using actuator::DecodeStatus;

RobotIo::RobotIo(can::CanBus* const (&buses)[kIoBuses])
    : map_(config::kCanMap, config::kProtocol), imu_(config::kImuCan) {
  for (int b = 0; b < kIoBuses; ++b) bus_[b] = buses[b];
}

void RobotIo::handleFrame(int bus, const can::CanFrame& f, int64_t tick, RxReport& rep) {
  BusIoCounters& c = counters_[bus];
  ++c.rx_frames;
  if (f.error) {
    ++c.error_frames;
    ++rep.error_frames;
    const can::ErrorInfo e = can::decodeErrorFrame(f);
    // Bus-off latches until the controller reports it restarted.
    if (e.bus_off) health_.bus_off[bus] = true;
    else if (e.restarted || e.back_to_active) health_.bus_off[bus] = false;
    return;
  }
  if (bus == config::kImuCan.bus) {
    ImuSample s;
    const imu::ImuAssembler::Result r = imu_.push(f, s);
    if (r == imu::ImuAssembler::Result::kSample) {
      ++c.imu_frames;
      ++rep.imu_samples;
      sensors_.imu = s;
      health_.imu = s;
      health_.last_imu_tick = tick;
      return;
    }
    if (r == imu::ImuAssembler::Result::kMalformed) {
      ++c.malformed;
      ++rep.malformed;
      return;
    }
    if (r == imu::ImuAssembler::Result::kNone) {
      ++c.imu_frames;  // part of a sample still being assembled
      return;
    }
    // kIgnored: not an IMU frame; maybe a motor reply on a shared bus.
  }
  if (bus >= config::kNumCanBuses) {
    ++c.unknown;
    return;
  }
  int j = -1;
  JointSensors js = sensors_.joints;
  const DecodeStatus s = map_.decode(bus, f, js, &j);
  if (s == DecodeStatus::kOk && j >= 0 && std::isfinite(js.q[j]) && std::isfinite(js.qd[j]) &&
      std::isfinite(js.tau[j])) {
    sensors_.joints.q[j] = js.q[j];
    sensors_.joints.qd[j] = js.qd[j];
    sensors_.joints.tau[j] = js.tau[j];
    health_.last_reply_tick[j] = tick;
    ++c.replies;
    ++rep.replies;
  } else if (s == DecodeStatus::kWrongId || s == DecodeStatus::kNotData) {
    ++c.unknown;  // someone else's frame (or our own echo): not ours to judge
  } else {
    ++c.malformed;
    ++rep.malformed;
  }
}

RxReport RobotIo::receive(int64_t tick, double time) {
  RxReport rep;
  health_.tick = tick;
  sensors_.time = time;
  for (int b = 0; b < kIoBuses; ++b) {
    if (!bus_[b]) continue;
    can::CanFrame f;
    // Bounded: a babbling bus cannot hold the tick forever.
    for (int n = 0; n < 256 && bus_[b]->receive(f); ++n) handleFrame(b, f, tick, rep);
    // A bus whose controller says bus-off is unusable too; one that says
    // stopped has lost its device or interface (named as such, not bus-off).
    const can::BusState st = bus_[b]->state();
    if (st == can::BusState::kBusOff) health_.bus_off[b] = true;
    if (st == can::BusState::kStopped) health_.bus_lost[b] = true;
  }
  return rep;
}

void RobotIo::account(int bus, can::Status s, TxReport& rep) {
  BusIoCounters& c = counters_[bus];
  if (can::accepted(s)) {
    ++c.tx_frames;
    ++rep.sent;
  } else if (s == can::Status::kTxFull) {
    ++c.tx_full;
    ++rep.tx_full;
  } else {
    ++c.tx_failed;
    ++rep.failed;
    if (s == can::Status::kBusOff) health_.bus_off[bus] = true;
    if (s == can::Status::kNetDown || s == can::Status::kNoDevice) health_.bus_lost[bus] = true;
  }
}

TxReport RobotIo::send(const ActuatorCommand& cmd) {
  TxReport rep;
  actuator::BusFrame frames[kNumJoints];
  rep.encode = map_.encode(cmd, frames);
  // Round-robin over the buses: joint k of every leg's bus, k = abad, hip, knee.
  for (int k = 0; k < kJointsPerLeg; ++k) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const actuator::BusFrame& bf = frames[kJointsPerLeg * leg + k];
      if (bf.bus < 0 || bf.bus >= kIoBuses || !bus_[bf.bus]) {
        ++rep.failed;
        continue;
      }
      account(bf.bus, bus_[bf.bus]->send(bf.frame), rep);
    }
  }
  return rep;
}

can::Status RobotIo::sendSpecial(int joint, actuator::SpecialCommand c) {
  if (joint < 0 || joint >= kNumJoints) return can::Status::kInvalid;
  const config::JointCanMap& jm = map_.joint(joint);
  if (jm.bus < 0 || jm.bus >= kIoBuses || !bus_[jm.bus]) return can::Status::kNetDown;
  can::CanFrame f;
  actuator::encodeSpecial(c, uint8_t(jm.motor_id), f);
  TxReport rep;
  const can::Status s = bus_[jm.bus]->send(f);
  account(jm.bus, s, rep);
  return s;
}

}  // namespace omnileap::fw
