#include "hil/emulator/actuator_emulator.hpp"

#include "drivers/can/can_error.hpp"

namespace omnileap::hil {

using actuator::SpecialCommand;

ActuatorEmulator::ActuatorEmulator(RobotSimulator& sim, can::CanBus* const (&buses)[kEmuBuses],
                                   const EmulatorConfig& cfg)
    : sim_(sim), cfg_(cfg), map_(config::kCanMap, config::kProtocol) {
  for (int b = 0; b < kEmuBuses; ++b) bus_[b] = buses[b];
}

void ActuatorEmulator::handleFrame(int bus, const can::CanFrame& f) {
  if (f.error || f.rtr || f.extended) {
    ++unknown_frames_;
    return;
  }
  const int j = map_.jointOf(bus, f.id);
  if (j < 0) {
    ++unknown_frames_;
    return;
  }
  Motor& m = motor_[j];
  m.idle_ticks = 0;  // any frame with the motor's ID resets its CAN timeout
  ++m.pending_replies;
  const SpecialCommand sp = actuator::specialKind(f);
  if (sp != SpecialCommand::kNone) {
    ++m.counters.specials;
    if (sp == SpecialCommand::kEnterMotorMode) {
      if (!m.motor_mode) ++m.counters.enters;
      m.motor_mode = true;
      m.cmd = JointCommand{};  // the board starts from a zero command
      m.enter_tick = ticks_;
    } else if (sp == SpecialCommand::kExitMotorMode) {
      m.motor_mode = false;
      m.cmd = JointCommand{};
    } else if (sp == SpecialCommand::kSetZero) {
      // The board stores its present reading as the new zero.
      const SensorData s = sim_.sensors();
      const config::JointCanMap& jm = map_.joint(j);
      m.zero = jm.direction * (s.joints.q[j] - jm.offset) * jm.extra_ratio;
    }
    return;
  }
  m.in_set = true;  // a command frame (even a malformed one) is this motor's frame of the set
  JointCommand c;
  if (f.dlc != 8 || !actuator::decodeCommand(f, map_.protocol(), c)) {
    ++malformed_frames_;
    return;  // the board still answers (the reply is counted above)
  }
  ++m.counters.commands;
  if (observer_) {
    JointCommand abs = c;
    abs.q_ref += m.zero;
    observer_(observer_ctx_, j, map_.toJointCommand(j, abs));
  }
  if (m.motor_mode) m.cmd = c;  // REST mode ignores the command fields
}

void ActuatorEmulator::tick(double dt) {
  for (int b = 0; b < kEmuBuses; ++b) {
    if (!bus_[b]) continue;
    can::CanFrame f;
    while (bus_[b]->receive(f)) {
      if (bus_off_[b]) continue;  // a bus-off bus delivers nothing
      if (b < config::kNumCanBuses) handleFrame(b, f);
    }
  }
  step(dt);
}

bool ActuatorEmulator::required(int joint) const {
  const int b = map_.joint(joint).bus;
  return bus_[b] != nullptr && !bus_off_[b];
}

int ActuatorEmulator::commandsInSet() const {
  int n = 0;
  for (int j = 0; j < kNumJoints; ++j) n += motor_[j].in_set ? 1 : 0;
  return n;
}

uint32_t ActuatorEmulator::incompleteBuses() const {
  uint32_t m = 0;
  for (int j = 0; j < kNumJoints; ++j)
    if (required(j) && !motor_[j].in_set) m |= 1u << map_.joint(j).bus;
  return m;
}

bool ActuatorEmulator::receiveCommandSet() {
  bool complete = true;
  for (int b = 0; b < kEmuBuses; ++b) {
    if (!bus_[b]) continue;
    if (bus_off_[b]) {  // delivers nothing, as in tick()
      can::CanFrame f;
      while (bus_[b]->receive(f)) {
      }
      continue;
    }
    for (;;) {
      // Stop at this bus's set boundary: the next frame may be the next tick's.
      bool bus_done = true;
      for (int j = 0; j < kNumJoints; ++j)
        if (map_.joint(j).bus == b && required(j) && !motor_[j].in_set) bus_done = false;
      if (bus_done && b < config::kNumCanBuses) break;
      can::CanFrame f;
      if (!bus_[b]->receive(f)) {
        if (!bus_done) complete = false;
        break;
      }
      if (b < config::kNumCanBuses) handleFrame(b, f);
    }
  }
  return complete;
}

void ActuatorEmulator::step(double dt) {
  for (int j = 0; j < kNumJoints; ++j) motor_[j].in_set = false;
  // CAN timeout and the joint-space command the model applies.
  for (int j = 0; j < kNumJoints; ++j) {
    Motor& m = motor_[j];
    if (m.pending_replies == 0 && m.idle_ticks < cfg_.can_timeout_ticks &&
        ++m.idle_ticks == cfg_.can_timeout_ticks && m.motor_mode) {
      m.cmd.kp = 0.0;
      m.cmd.kd = 0.0;
      m.cmd.tau_ff = 0.0;
      ++m.counters.timeouts;
    }
    if (!m.motor_mode) {
      applied_.joint[j] = JointCommand{};
      continue;
    }
    JointCommand abs = m.cmd;
    abs.q_ref += m.zero;
    applied_.joint[j] = map_.toJointCommand(j, abs);
  }
  sim_.step(applied_, dt);
  ++ticks_;
  const SensorData s = sim_.sensors();
  sendReplies(s);
  if (imu_fault_ != ImuFault::kStopped) sendImu(s);
}

void ActuatorEmulator::setReplyDelay(int joint, int ticks) {
  if (joint < 0 || joint >= kNumJoints) return;
  motor_[joint].delay = ticks < 0 ? 0 : (ticks > kMaxReplyDelayTicks ? kMaxReplyDelayTicks : ticks);
}

void ActuatorEmulator::sendReply(Motor& m, int bus, const can::CanFrame& f, int n) {
  for (int k = 0; k < n; ++k) {
    can::CanFrame out = f;
    if (corrupt_[bus] > 0) {
      --corrupt_[bus];
      out.dlc = 3;
    }
    if (can::accepted(bus_[bus]->send(out))) ++m.counters.replies;
  }
}

void ActuatorEmulator::sendReplies(const SensorData& s) {
  constexpr int kSlots = kMaxReplyDelayTicks + 1;
  const int slot = int(ticks_ % kSlots);
  for (int j = 0; j < kNumJoints; ++j) {
    Motor& m = motor_[j];
    const int n = m.pending_replies;
    m.pending_replies = 0;
    const config::JointCanMap& jm = map_.joint(j);
    if (!bus_[jm.bus] || bus_off_[jm.bus] || m.drop_replies) {
      for (int& h : m.held_n) h = 0;
      continue;
    }
    actuator::MotorReply r;
    r.motor_id = uint8_t(jm.motor_id);
    const double q = m.forge ? m.forge_q : s.joints.q[j];
    r.position = jm.direction * (q - jm.offset) * jm.extra_ratio - m.zero;
    r.velocity = jm.direction * s.joints.qd[j] * jm.extra_ratio;
    r.torque = jm.direction * s.joints.tau[j] / jm.extra_ratio;
    r.has_vbus = cfg_.reply_with_vbus;
    r.vbus = cfg_.vbus;
    can::CanFrame f;
    actuator::encodeReply(r, map_.protocol(), cfg_.reply_with_vbus, f);
    // This tick's replies into the ring; out go those of `delay` ticks ago
    // (and any older still held, when the delay shrank).
    m.held[slot] = f;
    m.held_n[slot] = n;
    for (int age = kSlots - 1; age >= m.delay; --age) {
      const int k = int((ticks_ - age) % kSlots + kSlots) % kSlots;
      if (m.held_n[k] == 0) continue;
      sendReply(m, jm.bus, m.held[k], m.held_n[k]);
      m.held_n[k] = 0;
    }
  }
}

void ActuatorEmulator::sendImu(const SensorData& s) {
  const int b = config::kImuCan.bus;
  if (b < 0 || b >= kEmuBuses || !bus_[b] || bus_off_[b]) return;
  ImuSample sample = s.imu;
  sample.sequence = imu_seq_++;
  if (imu_fault_ == ImuFault::kSaturated) {
    sample.gyro = Vec3::Constant(config::kImuCan.gyro_range);
    sample.accel = Vec3::Constant(config::kImuCan.accel_range);
  }
  can::CanFrame frames[3];
  imu::encodeImu(sample, config::kImuCan, frames);
  if (imu_fault_ == ImuFault::kNaN) {
    // A NaN sample has no code on the wire: the quaternion goes out all zero.
    for (int k = 0; k < 7; ++k) frames[0].data[k] = 0;
  }
  for (const can::CanFrame& f : frames) bus_[b]->send(f);
}

void ActuatorEmulator::setBusOff(int bus) {
  if (bus < 0 || bus >= kEmuBuses || !bus_[bus]) return;
  can::CanFrame e;
  e.error = true;
  e.id = can::err::kBusOff;
  e.dlc = 8;
  bus_[bus]->send(e);
  bus_off_[bus] = true;
}

void ActuatorEmulator::clearBusOff(int bus) {
  if (bus < 0 || bus >= kEmuBuses || !bus_[bus]) return;
  bus_off_[bus] = false;
  can::CanFrame e;
  e.error = true;
  e.id = can::err::kRestarted;
  e.dlc = 8;
  bus_[bus]->send(e);
}

can::Status ActuatorEmulator::injectFrame(int bus, const can::CanFrame& f) {
  if (bus < 0 || bus >= kEmuBuses || !bus_[bus]) return can::Status::kInvalid;
  return bus_[bus]->send(f);
}

}  // namespace omnileap::hil
