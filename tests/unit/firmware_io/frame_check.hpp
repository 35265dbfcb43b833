// Checks on the command frames a test run put on the wire (recorded by the
// rig's tap): every command frame decodes to finite values inside the
// configured limits. The limits are compared with one quantisation step of
// slack, because the encoder truncates (a value on a limit may decode up to
// one step below it).
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/firmware_io/fw_rig.hpp"

namespace rig {

struct Steps {
  double p, v, kp, kd, t;
};
inline Steps steps() {
  const config::ActuatorProtocol& P = config::kProtocol;
  return {actuator::quantStep(P.p_min, P.p_max, actuator::kPosBits),
          actuator::quantStep(P.v_min, P.v_max, actuator::kVelBits),
          actuator::quantStep(P.kp_min, P.kp_max, actuator::kGainBits),
          actuator::quantStep(P.kd_min, P.kd_max, actuator::kGainBits),
          actuator::quantStep(P.t_min, P.t_max, actuator::kTorqueBits)};
}

// Joint-space command of a tapped command frame; false for special frames.
inline bool decodeTapped(const Rig& r, const Tapped& t, int& joint, JointCommand& c) {
  if (actuator::specialKind(t.frame) != actuator::SpecialCommand::kNone) return false;
  joint = r.emu().busMap().jointOf(t.bus, t.frame.id);
  JointCommand m;
  if (joint < 0 || !actuator::decodeCommand(t.frame, config::kProtocol, m)) return false;
  c = r.emu().busMap().toJointCommand(joint, m);
  return true;
}

// Every command frame sent so far is finite and within the limits; returns the count.
inline int expectAllFramesWithinLimits(const Rig& r) {
  const Steps s = steps();
  const config::JointLimits& L = config::kRobot.limits;
  const config::SafetyParams& S = config::kSafety;
  int n = 0;
  for (const Tapped& t : r.toModel()) {
    int j;
    JointCommand c;
    if (!decodeTapped(r, t, j, c)) continue;
    ++n;
    const int k = j % kJointsPerLeg;
    EXPECT_TRUE(std::isfinite(c.q_ref) && std::isfinite(c.qd_ref) && std::isfinite(c.kp) && std::isfinite(c.kd) &&
                std::isfinite(c.tau_ff));
    EXPECT_GE(c.q_ref, L.q_min[k] - s.p) << "tick " << t.tick << " joint " << j;
    EXPECT_LE(c.q_ref, L.q_max[k] + s.p) << "tick " << t.tick << " joint " << j;
    EXPECT_LE(std::fabs(c.qd_ref), L.qd_max[k] + s.v) << "tick " << t.tick << " joint " << j;
    EXPECT_GE(c.kp, 0.0);
    EXPECT_LE(c.kp, S.kp_max + s.kp) << "tick " << t.tick << " joint " << j;
    EXPECT_GE(c.kd, 0.0);
    EXPECT_LE(c.kd, S.kd_max + s.kd) << "tick " << t.tick << " joint " << j;
    EXPECT_LE(std::fabs(c.tau_ff), L.tau_max[k] + s.t) << "tick " << t.tick << " joint " << j;
  }
  return n;
}

// Every command frame of ticks >= from is the damped safe command; returns the count.
inline int expectDampedFrom(const Rig& r, int64_t from) {
  const Steps s = steps();
  int n = 0;
  for (const Tapped& t : r.toModel()) {
    int j;
    JointCommand c;
    if (t.tick < from || !decodeTapped(r, t, j, c)) continue;
    ++n;
    EXPECT_EQ(c.kp, 0.0) << "tick " << t.tick << " joint " << j;
    EXPECT_LE(std::fabs(c.tau_ff), s.t) << "tick " << t.tick << " joint " << j;  // 0 within one step
    EXPECT_NEAR(c.kd, config::kSafety.safe_kd, s.kd) << "tick " << t.tick << " joint " << j;
    EXPECT_LE(std::fabs(c.qd_ref), s.v) << "tick " << t.tick << " joint " << j;
  }
  return n;
}

}  // namespace rig
