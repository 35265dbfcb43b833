// Mini Cheetah actuator protocol: byte layout worked out by hand, the
// firmware's truncating quantisation, round trips over the whole range,
// clamping, the NaN policy, special frames and the joint <-> motor mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "drivers/actuator/actuator_bus_map.hpp"
#include "drivers/actuator/actuator_protocol.hpp"

namespace omnileap::actuator {
namespace {

// The Ben Katz defaults written out here, so the hand-computed vectors do
// not depend on the robot configuration.
constexpr config::ActuatorProtocol kP{-12.5, 12.5, -65.0, 65.0, 0.0, 500.0, 0.0, 5.0, -18.0, 18.0, 0.0, 40.0, 0u};

void expectBytes(const can::CanFrame& f, std::initializer_list<int> bytes) {
  ASSERT_EQ(f.dlc, bytes.size());
  int k = 0;
  for (int b : bytes) {
    EXPECT_EQ(int(f.data[k]), b) << "byte " << k;
    ++k;
  }
}

TEST(Quantisation, TruncatesLikeFirmware) {
  // p = 0: (0 + 12.5) * 65535 / 25 = 32767.5 -> (int) truncates to 32767 = 0x7FFF (not 0x8000).
  EXPECT_EQ(floatToUint(0.0, -12.5, 12.5, 16), 0x7FFFu);
  // 1.0: 13.5 * 65535 / 25 = 35388.9 -> 35388.
  EXPECT_EQ(floatToUint(1.0, -12.5, 12.5, 16), 35388u);
  // Ends and beyond: clamped to 0 and 2^bits - 1.
  EXPECT_EQ(floatToUint(-12.5, -12.5, 12.5, 16), 0u);
  EXPECT_EQ(floatToUint(12.5, -12.5, 12.5, 16), 65535u);
  EXPECT_EQ(floatToUint(-1e9, -12.5, 12.5, 16), 0u);
  EXPECT_EQ(floatToUint(1e9, -12.5, 12.5, 16), 65535u);
  EXPECT_EQ(floatToUint(5.0, 0.0, 5.0, 12), 4095u);
  EXPECT_EQ(floatToUint(std::numeric_limits<double>::infinity(), 0.0, 5.0, 12), 4095u);
  // Decoding: code * span / steps + min.
  EXPECT_DOUBLE_EQ(uintToFloat(0, -18.0, 18.0, 12), -18.0);
  EXPECT_DOUBLE_EQ(uintToFloat(4095, -18.0, 18.0, 12), 18.0);
  EXPECT_DOUBLE_EQ(uintToFloat(2047, -18.0, 18.0, 12), 2047.0 * 36.0 / 4095.0 - 18.0);
  EXPECT_DOUBLE_EQ(quantStep(-12.5, 12.5, 16), 25.0 / 65535.0);
}

TEST(Quantisation, ReencodingADecodedValueGivesTheSameCode) {
  // Every code of every field: decode then encode is the identity (pure
  // float truncation would lose one code for thousands of 16-bit positions).
  struct Field {
    double lo, hi;
    int bits;
  };
  const Field fields[] = {{kP.p_min, kP.p_max, 16}, {kP.v_min, kP.v_max, 12},  {kP.kp_min, kP.kp_max, 12},
                          {kP.kd_min, kP.kd_max, 12}, {kP.t_min, kP.t_max, 12}, {kP.vbus_min, kP.vbus_max, 8},
                          {-45.0, 45.0, 12},          {-24.0, 24.0, 12}};
  for (const Field& f : fields)
    for (uint32_t c = 0; c < (1u << f.bits); ++c)
      ASSERT_EQ(floatToUint(uintToFloat(c, f.lo, f.hi, f.bits), f.lo, f.hi, f.bits), c) << f.lo << " " << f.hi;
}

TEST(Command, ZeroCommandBytesByHand) {
  can::CanFrame f;
  EXPECT_EQ(encodeCommand(JointCommand{}, kP, 1, f), kEncodeOk);
  EXPECT_EQ(f.id, 1u);
  EXPECT_FALSE(f.extended);
  // p 0 -> 0x7FFF; v 0: 65*4095/130 = 2047.5 -> 0x7FF; kp 0 -> 0; kd 0 -> 0;
  // t 0: 18*4095/36 = 2047.5 -> 0x7FF.
  // [0]=7F [1]=FF [2]=v>>4=7F [3]=(v&F)<<4|kp>>8=F0 [4]=00 [5]=00 [6]=(kd&F)<<4|t>>8=07 [7]=FF
  expectBytes(f, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF});
}

TEST(Command, GeneralCommandBytesByHand) {
  JointCommand c;
  c.q_ref = 1.0;   // 13.5*65535/25 = 35388.9  -> 35388 = 0x8A3C
  c.qd_ref = -2.0; // 63*4095/130  = 1984.5    -> 1984  = 0x7C0
  c.kp = 20.0;     // 20*4095/500  = 163.8     -> 163   = 0x0A3
  c.kd = 0.5;      // 0.5*4095/5   = 409.5     -> 409   = 0x199
  c.tau_ff = 3.0;  // 21*4095/36   = 2388.75   -> 2388  = 0x954
  can::CanFrame f;
  EXPECT_EQ(encodeCommand(c, kP, 3, f), kEncodeOk);
  EXPECT_EQ(f.id, 3u);
  // [0]=8A [1]=3C [2]=7C [3]=0<<4|0=00 [4]=A3 [5]=19 [6]=9<<4|9=99 [7]=54
  expectBytes(f, {0x8A, 0x3C, 0x7C, 0x00, 0xA3, 0x19, 0x99, 0x54});
  JointCommand d;
  ASSERT_TRUE(decodeCommand(f, kP, d));
  EXPECT_DOUBLE_EQ(d.q_ref, 35388.0 * 25.0 / 65535.0 - 12.5);
  EXPECT_DOUBLE_EQ(d.kp, 163.0 * 500.0 / 4095.0);
}

TEST(Command, RoundTripWithinOneStepOverWholeRange) {
  const double sp = quantStep(kP.p_min, kP.p_max, 16), sv = quantStep(kP.v_min, kP.v_max, 12),
               skp = quantStep(kP.kp_min, kP.kp_max, 12), skd = quantStep(kP.kd_min, kP.kd_max, 12),
               st = quantStep(kP.t_min, kP.t_max, 12);
  const int n = 20001;
  for (int k = 0; k < n; ++k) {
    const double a = double(k) / double(n - 1);  // 0..1 inclusive
    JointCommand c;
    c.q_ref = kP.p_min + a * (kP.p_max - kP.p_min);
    c.qd_ref = kP.v_max - a * (kP.v_max - kP.v_min);
    c.kp = kP.kp_min + a * (kP.kp_max - kP.kp_min);
    c.kd = kP.kd_max - a * (kP.kd_max - kP.kd_min);
    c.tau_ff = kP.t_min + std::fmod(a * 7.0, 1.0) * (kP.t_max - kP.t_min);
    can::CanFrame f;
    const uint8_t flags = encodeCommand(c, kP, 1, f);
    JointCommand d;
    ASSERT_TRUE(decodeCommand(f, kP, d)) << k;
    if (flags & kEncodeAvoidedSpecial) continue;  // checked in its own test
    // Truncation: decoded value is at or below the input (up to the encoder's
    // 1e-6-code nudge), by less than one step.
    EXPECT_LE(d.q_ref, c.q_ref + 1e-6 * sp);
    EXPECT_LT(c.q_ref - d.q_ref, sp);
    EXPECT_LE(d.qd_ref, c.qd_ref + 1e-6 * sv);
    EXPECT_LT(c.qd_ref - d.qd_ref, sv);
    EXPECT_LE(d.kp, c.kp + 1e-6 * skp);
    EXPECT_LT(c.kp - d.kp, skp);
    EXPECT_LE(d.kd, c.kd + 1e-6 * skd);
    EXPECT_LT(c.kd - d.kd, skd);
    EXPECT_LE(d.tau_ff, c.tau_ff + 1e-6 * st);
    EXPECT_LT(c.tau_ff - d.tau_ff, st);
  }
}

TEST(Command, ClampsAtBothEnds) {
  JointCommand hi{100.0, 1000.0, 9999.0, 99.0, 50.0};
  can::CanFrame f;
  EXPECT_TRUE(encodeCommand(hi, kP, 1, f) & kEncodeClamped);
  // All at maximum with t = 0xFFF: FF x 8 is NOT a special frame (those end FC..FE).
  expectBytes(f, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF});
  EXPECT_EQ(specialKind(f), SpecialCommand::kNone);
  JointCommand lo{-100.0, -1000.0, -1.0, -1.0, -50.0};
  EXPECT_TRUE(encodeCommand(lo, kP, 1, f) & kEncodeClamped);
  expectBytes(f, {0, 0, 0, 0, 0, 0, 0, 0});
  JointCommand d;
  ASSERT_TRUE(decodeCommand(f, kP, d));
  EXPECT_DOUBLE_EQ(d.q_ref, -12.5);
  EXPECT_DOUBLE_EQ(d.tau_ff, -18.0);
  // In range exactly at the ends: not flagged as clamped.
  EXPECT_EQ(encodeCommand(JointCommand{12.5, -65.0, 500.0, 0.0, -18.0}, kP, 1, f), kEncodeOk);
}

TEST(Command, NonFiniteNeverCommandsMotion) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const JointCommand bad[] = {{nan, 0, 50, 1, 0}, {10, nan, 50, 1, 0}, {0.5, 0, nan, 1, 2},
                              {0.5, 0, 50, nan, 2}, {0.5, 0, 50, 1, nan}, {inf, 0, 50, 1, 0},
                              {0.5, -inf, 50, 1, 0}};
  for (const JointCommand& c : bad) {
    can::CanFrame f;
    const uint8_t flags = encodeCommand(c, kP, 2, f);
    EXPECT_TRUE(flags & kEncodeNonFinite);
    JointCommand d;
    ASSERT_TRUE(decodeCommand(f, kP, d));
    // No stiffness, no damping: position/velocity targets have no effect.
    EXPECT_EQ(d.kp, 0.0);
    EXPECT_EQ(d.kd, 0.0);
    // Feed-forward code 2047 = -0.0044 N m: within half a step of zero (4095 steps have no exact 0).
    EXPECT_LE(std::abs(d.tau_ff), 0.5 * quantStep(kP.t_min, kP.t_max, 12) + 1e-12);
    // Same bytes as the all-zero command worked out above.
    expectBytes(f, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF});
  }
}

TEST(Command, NeverEmitsASpecialFrame) {
  // t = 17.985: 35.985*4095/36 = 4093.29 -> 4093 = 0xFFD; with p, v, kp, kd at
  // their maxima the packed bytes would be FF x 7 + FD (exit motor mode).
  JointCommand c{12.5, 65.0, 500.0, 5.0, 17.985};
  can::CanFrame f;
  const uint8_t flags = encodeCommand(c, kP, 1, f);
  EXPECT_TRUE(flags & kEncodeAvoidedSpecial);
  EXPECT_EQ(specialKind(f), SpecialCommand::kNone);
  // kd lowered by one code: 0xFFE -> [5]=FF [6]=E<<4|F=EF.
  expectBytes(f, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xEF, 0xFD});
  JointCommand d;
  ASSERT_TRUE(decodeCommand(f, kP, d));
  EXPECT_NEAR(d.kd, 5.0 - 5.0 / 4095.0, 1e-12);
}

TEST(Special, FramesAndRecognition) {
  can::CanFrame f;
  encodeSpecial(SpecialCommand::kEnterMotorMode, 3, f);
  EXPECT_EQ(f.id, 3u);
  expectBytes(f, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC});
  EXPECT_EQ(specialKind(f), SpecialCommand::kEnterMotorMode);
  encodeSpecial(SpecialCommand::kExitMotorMode, 3, f);
  EXPECT_EQ(f.data[7], 0xFD);
  EXPECT_EQ(specialKind(f), SpecialCommand::kExitMotorMode);
  encodeSpecial(SpecialCommand::kSetZero, 3, f);
  EXPECT_EQ(f.data[7], 0xFE);
  EXPECT_EQ(specialKind(f), SpecialCommand::kSetZero);
  JointCommand d;
  EXPECT_FALSE(decodeCommand(f, kP, d));  // not a command
  f.data[3] = 0xFE;
  EXPECT_EQ(specialKind(f), SpecialCommand::kNone);
  f.data[3] = 0xFF;
  f.dlc = 7;
  EXPECT_EQ(specialKind(f), SpecialCommand::kNone);
}

TEST(Reply, BytesByHand) {
  // Motor 2, p = -1: 11.5*65535/25 = 30146.1 -> 30146 = 0x75C2;
  // v = 10: 75*4095/130 = 2362.5 -> 0x93A; torque -4: 14*4095/36 = 1592.5 -> 0x638.
  // [0]=02 [1]=75 [2]=C2 [3]=v>>4=93 [4]=(v&F)<<4|i>>8=A6 [5]=38
  const uint8_t bytes[6] = {0x02, 0x75, 0xC2, 0x93, 0xA6, 0x38};
  can::CanFrame f = can::makeFrame(0, bytes, 6);
  MotorReply r;
  ASSERT_EQ(decodeReply(f, kP, r), DecodeStatus::kOk);
  EXPECT_EQ(r.motor_id, 2);
  EXPECT_DOUBLE_EQ(r.position, 30146.0 * 25.0 / 65535.0 - 12.5);
  EXPECT_DOUBLE_EQ(r.velocity, 2362.0 * 130.0 / 4095.0 - 65.0);
  EXPECT_DOUBLE_EQ(r.torque, 1592.0 * 36.0 / 4095.0 - 18.0);
  EXPECT_FALSE(r.has_vbus);
  can::CanFrame g;
  MotorReply src;
  src.motor_id = 2;
  src.position = -1.0;
  src.velocity = 10.0;
  src.torque = -4.0;
  encodeReply(src, kP, false, g);
  EXPECT_TRUE(g.sameContent(f));
  // Extremes.
  const uint8_t mx[6] = {1, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  ASSERT_EQ(decodeReply(can::makeFrame(0, mx, 6), kP, r), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(r.position, 12.5);
  EXPECT_DOUBLE_EQ(r.velocity, 65.0);
  EXPECT_DOUBLE_EQ(r.torque, 18.0);
}

TEST(Reply, SevenByteVariantWithBusVoltage) {
  // [6] = 0x80 = 128 -> 128 * 40 / 255 = 20.078 V.
  const uint8_t bytes[7] = {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x80};
  MotorReply r;
  ASSERT_EQ(decodeReply(can::makeFrame(0, bytes, 7), kP, r), DecodeStatus::kOk);
  EXPECT_TRUE(r.has_vbus);
  EXPECT_DOUBLE_EQ(r.vbus, 128.0 * 40.0 / 255.0);
  EXPECT_DOUBLE_EQ(r.position, 32767.0 * 25.0 / 65535.0 - 12.5);
}

TEST(Reply, RejectsWrongIdDlcAndKind) {
  const uint8_t bytes[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  MotorReply r;
  EXPECT_EQ(decodeReply(can::makeFrame(1, bytes, 6), kP, r), DecodeStatus::kWrongId);
  for (uint8_t dlc : {0, 1, 5, 8}) EXPECT_EQ(decodeReply(can::makeFrame(0, bytes, dlc), kP, r), DecodeStatus::kWrongDlc);
  can::CanFrame e = can::makeFrame(0, bytes, 6);
  e.extended = true;
  EXPECT_EQ(decodeReply(e, kP, r), DecodeStatus::kWrongId);
  e.extended = false;
  e.rtr = true;
  EXPECT_EQ(decodeReply(e, kP, r), DecodeStatus::kNotData);
}

// FL_hip (joint 4) reversed, offset 0.3 rad, 2:1 extra ratio, on bus 1 ID 2.
config::CanMap skewedMap() {
  config::CanMap m{};
  for (int j = 0; j < kNumJoints; ++j) m.joint[j] = {j / 3, unsigned(j % 3 + 1), 1.0, 0.0, 1.0};
  m.joint[4] = {1, 2, -1.0, 0.3, 2.0};
  return m;
}

TEST(BusMap, JointToMotorWithDirectionOffsetRatio) {
  ActuatorBusMap map(skewedMap(), kP);
  ASSERT_EQ(map.validate(), MapError::kMapOk);
  ActuatorCommand cmd;
  // Joint: q 0.8, qd 1, kp 40, kd 2, tau 6. Motor: p = -(0.8-0.3)*2 = -1,
  // v = -1*1*2 = -2, kp = 40/4 = 10, kd = 2/4 = 0.5, t = -6/2 = -3.
  cmd.joint[4] = {0.8, 1.0, 40.0, 2.0, 6.0};
  BusFrame frames[kNumJoints];
  const EncodeReport rep = map.encode(cmd, frames);
  EXPECT_EQ(rep.clamped, 0);
  EXPECT_EQ(rep.non_finite, 0);
  EXPECT_EQ(frames[4].bus, 1);
  EXPECT_EQ(frames[4].frame.id, 2u);
  // p -1 -> 30146 = 0x75C2; v -2 -> 1984 = 0x7C0; kp 10: 81.9 -> 81 = 0x051;
  // kd 0.5 -> 409 = 0x199; t -3: 15*4095/36 = 1706.25 -> 1706 = 0x6AA.
  expectBytes(frames[4].frame, {0x75, 0xC2, 0x7C, 0x00, 0x51, 0x19, 0x96, 0xAA});
  // Inverse mapping gives the joint command back (exact up to rounding).
  const JointCommand back = map.toJointCommand(4, map.toMotor(4, cmd.joint[4]));
  EXPECT_NEAR(back.q_ref, 0.8, 1e-12);
  EXPECT_NEAR(back.qd_ref, 1.0, 1e-12);
  EXPECT_NEAR(back.kp, 40.0, 1e-12);
  EXPECT_NEAR(back.kd, 2.0, 1e-12);
  EXPECT_NEAR(back.tau_ff, 6.0, 1e-12);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(frames[j].bus, j / 3);
    EXPECT_EQ(frames[j].frame.id, unsigned(j % 3 + 1));
  }
}

TEST(BusMap, MotorReplyToJointAndTorqueLawIsPreserved) {
  ActuatorBusMap map(skewedMap(), kP);
  MotorReply r;
  r.motor_id = 2;
  r.position = -1.0;
  r.velocity = 10.0;
  r.torque = -4.0;
  can::CanFrame f;
  encodeReply(r, kP, false, f);
  JointSensors js;
  int j = -1;
  ASSERT_EQ(map.decode(1, f, js, &j), DecodeStatus::kOk);
  EXPECT_EQ(j, 4);
  // q = -1 * (-1) / 2 + 0.3 = 0.8; qd = -10/2 = -5; tau = -1 * -4 * 2 = 8.
  EXPECT_NEAR(js.q[4], 0.8, quantStep(kP.p_min, kP.p_max, 16) / 2.0);
  EXPECT_NEAR(js.qd[4], -5.0, quantStep(kP.v_min, kP.v_max, 12) / 2.0);
  EXPECT_NEAR(js.tau[4], 8.0, quantStep(kP.t_min, kP.t_max, 12) * 2.0);
  // Impedance law: motor torque mapped to joint space equals the joint-space law.
  const JointCommand jc{0.7, 0.2, 30.0, 1.5, -2.0};
  const double qj = 0.55, qdj = -0.4;
  const JointCommand mc = map.toMotor(4, jc);
  const double qm = -1.0 * (qj - 0.3) * 2.0, qdm = -1.0 * qdj * 2.0;
  const double tau_m = mc.kp * (mc.q_ref - qm) + mc.kd * (mc.qd_ref - qdm) + mc.tau_ff;
  MotorReply m;
  m.torque = tau_m;
  double q = 0, qd = 0, tau_j = 0;
  map.toJoint(4, m, q, qd, tau_j);
  EXPECT_NEAR(tau_j, jc.kp * (jc.q_ref - qj) + jc.kd * (jc.qd_ref - qdj) + jc.tau_ff, 1e-12);
  // Same reply on another bus belongs to another joint; an unmapped ID is reported.
  ASSERT_EQ(map.decode(2, f, js, &j), DecodeStatus::kOk);
  EXPECT_EQ(j, 7);
  r.motor_id = 9;
  encodeReply(r, kP, false, f);
  EXPECT_EQ(map.decode(1, f, js, &j), DecodeStatus::kUnknownMotor);
}

TEST(BusMap, DefaultConfigIsFourBusesOfThree) {
  ActuatorBusMap map(config::kCanMap, config::kProtocol);
  ASSERT_EQ(map.validate(), MapError::kMapOk);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(map.jointOf(j / 3, unsigned(j % 3 + 1)), j) << jointName(j);
  BusFrame frames[kNumJoints];
  map.encodeSpecialAll(SpecialCommand::kEnterMotorMode, frames);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(specialKind(frames[j].frame), SpecialCommand::kEnterMotorMode);
  EXPECT_STREQ(jointName(4), "FL_hip");
  EXPECT_STREQ(jointName(11), "RL_knee");
}

TEST(BusMap, NonFiniteJointCommandCounted) {
  ActuatorBusMap map(config::kCanMap, kP);
  ActuatorCommand cmd;
  cmd.joint[5].kp = std::numeric_limits<double>::quiet_NaN();
  cmd.joint[6].q_ref = 40.0;
  BusFrame frames[kNumJoints];
  const EncodeReport rep = map.encode(cmd, frames);
  EXPECT_EQ(rep.non_finite, 1);
  EXPECT_EQ(rep.clamped, 1);
}

TEST(BusMap, ValidationCatchesBadMaps) {
  config::CanMap m = skewedMap();
  m.joint[7].motor_id = 1;  // bus 2 now has two motor ID 1
  EXPECT_EQ(ActuatorBusMap(m, kP).validate(), MapError::kDuplicateMotor);
  m = skewedMap();
  m.joint[0].bus = 4;
  EXPECT_EQ(ActuatorBusMap(m, kP).validate(), MapError::kBusOutOfRange);
  m = skewedMap();
  m.joint[3].direction = 0.5;
  EXPECT_EQ(ActuatorBusMap(m, kP).validate(), MapError::kBadDirection);
  m = skewedMap();
  m.joint[3].extra_ratio = 0.0;
  EXPECT_EQ(ActuatorBusMap(m, kP).validate(), MapError::kBadRatio);
  m = skewedMap();
  m.joint[2].motor_id = 0;  // the master ID
  ActuatorBusMap bad(m, kP);
  EXPECT_EQ(bad.validate(), MapError::kMotorIdOutOfRange);
  EXPECT_EQ(bad.errorJoint(), 2);
}

}  // namespace
}  // namespace omnileap::actuator
