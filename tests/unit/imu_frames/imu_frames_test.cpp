// IMU CAN frames: byte layout worked out by hand, round trip within the
// quantisation, sequence wrap, and assembly only of complete sequences.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "drivers/imu/imu_frames.hpp"

namespace omnileap::imu {
namespace {

// Local parameters so the vectors do not depend on the configuration.
constexpr config::ImuCanParams kI{4, 0x100u, 0x101u, 0x102u, 32.767, 327.67};  // 1 mrad/s and 10 mm/s^2 per code

void expectBytes(const can::CanFrame& f, std::initializer_list<int> bytes) {
  ASSERT_EQ(f.dlc, bytes.size());
  int k = 0;
  for (int b : bytes) {
    EXPECT_EQ(int(f.data[k]), b) << "byte " << k;
    ++k;
  }
}

TEST(ImuFrames, IdentityAndUnitAxisBytesByHand) {
  ImuSample s;
  s.sequence = 0x1A5;  // only the low byte 0xA5 goes on the wire
  can::CanFrame f[3];
  ASSERT_TRUE(encodeImu(s, kI, f));
  EXPECT_EQ(f[0].id, 0x100u);
  // w = 1 -> 8191 = 0x1FFF in the top 14 of 56 bits: 01111111 111111|00 ... ->
  // bytes 7F FC 00 00 00 00 00, then the sequence.
  expectBytes(f[0], {0x7F, 0xFC, 0, 0, 0, 0, 0, 0xA5});
  expectBytes(f[1], {0, 0, 0, 0, 0, 0, 0xA5});
  expectBytes(f[2], {0, 0, 0, 0, 0, 0, 0xA5});
  // 180 deg about x: (w, x, y, z) = (0, 1, 0, 0): x = 0x1FFF at bits 41..28 ->
  // 0x1FFF << 28 = 0x0001FFF0000000 -> 00 01 FF F0 00 00 00.
  s.orientation = Quat(0, 1, 0, 0);
  ASSERT_TRUE(encodeImu(s, kI, f));
  expectBytes(f[0], {0x00, 0x01, 0xFF, 0xF0, 0, 0, 0, 0xA5});
  // x = -1 would be sent as w >= 0 form; z = -1 with w = +0 stays -1:
  // -8191 = 0x2001 (14-bit two's complement) in the low 14 bits -> ... 20 01.
  s.orientation = Quat(0, 0, 0, -1);
  ASSERT_TRUE(encodeImu(s, kI, f));
  expectBytes(f[0], {0, 0, 0, 0, 0, 0x20, 0x01, 0xA5});
}

TEST(ImuFrames, GyroAndAccelBytesByHand) {
  ImuSample s;
  // 1 mrad/s per code: x = 16.3835 -> 16383.5 rounds away from zero to 16384 = 0x4000;
  // y = -32.767 -> -32767 = 0x8001; z = 0.001 -> 1.
  s.gyro = Vec3(16.3835, -32.767, 0.001);
  // accel at rest: z = 9.81 -> 981 = 0x03D5; beyond the range clamps to 32767 = 0x7FFF.
  s.accel = Vec3(0, 1000.0, 9.81);
  s.sequence = 7;
  can::CanFrame f[3];
  ASSERT_TRUE(encodeImu(s, kI, f));
  EXPECT_EQ(f[1].id, 0x101u);
  expectBytes(f[1], {0x40, 0x00, 0x80, 0x01, 0x00, 0x01, 7});
  EXPECT_EQ(f[2].id, 0x102u);
  expectBytes(f[2], {0x00, 0x00, 0x7F, 0xFF, 0x03, 0xD5, 7});
  ImuFramePayload p;
  ASSERT_EQ(decodeImuFrame(f[1], kI, p), ImuDecodeStatus::kOk);
  EXPECT_EQ(p.kind, ImuFrameKind::kGyro);
  EXPECT_DOUBLE_EQ(p.v[0], 16384.0 / 32767.0 * 32.767);
  EXPECT_DOUBLE_EQ(p.v[1], -32.767);
}

TEST(ImuFrames, RoundTripWithinQuantisation) {
  ImuAssembler a(kI);
  uint32_t seq = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.013 * k;
    ImuSample s;
    s.orientation = Quat(Eigen::AngleAxisd(3.0 * std::sin(t), Vec3(std::cos(t), std::sin(2 * t), 0.5).normalized()));
    s.gyro = Vec3(30 * std::sin(t), -30 * std::cos(1.3 * t), 5 * std::sin(7 * t));
    s.accel = Vec3(100 * std::cos(t), 50 * std::sin(3 * t), 9.81 + 200 * std::sin(0.7 * t));
    s.sequence = seq++;
    can::CanFrame f[3];
    ASSERT_TRUE(encodeImu(s, kI, f));
    ImuSample o;
    EXPECT_EQ(a.push(f[0], o), ImuAssembler::Result::kNone);
    EXPECT_EQ(a.push(f[1], o), ImuAssembler::Result::kNone);
    ASSERT_EQ(a.push(f[2], o), ImuAssembler::Result::kSample);
    EXPECT_EQ(o.sequence, s.sequence);
    // Each component within half a code (1/8191/2) before renormalisation;
    // the rotation angle between them stays below ~4 half-codes.
    EXPECT_LT(s.orientation.angularDistance(o.orientation), 4.0 * 0.5 / 8191.0);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(o.gyro[i] - s.gyro[i]), 0.5 * kI.gyro_range / 32767.0 + 1e-12);
      EXPECT_LE(std::abs(o.accel[i] - s.accel[i]), 0.5 * kI.accel_range / 32767.0 + 1e-12);
    }
  }
  EXPECT_EQ(a.samples(), 2000u);
  EXPECT_EQ(a.incomplete(), 0u);
}

TEST(ImuFrames, SequenceWrapContinuesCounting) {
  ImuAssembler a(kI);
  const uint32_t sent[] = {253, 254, 255, 256, 257, 511, 512};
  uint32_t expect_seq[] = {253, 254, 255, 256, 257, 511, 512};
  int k = 0;
  for (uint32_t s32 : sent) {
    ImuSample s;
    s.sequence = s32;
    can::CanFrame f[3];
    encodeImu(s, kI, f);
    EXPECT_EQ(f[0].data[7], uint8_t(s32 & 0xFF));
    ImuSample o;
    a.push(f[2], o);
    a.push(f[0], o);
    ASSERT_EQ(a.push(f[1], o), ImuAssembler::Result::kSample);
    // 257 -> 511 is +254 on the wire (1 -> 255 = -2 as int8): the unwrap takes the
    // short way round, so a jump of more than 127 samples is seen as going back.
    if (s32 == 511) expect_seq[k] = 255;
    if (s32 == 512) expect_seq[k] = 256;
    EXPECT_EQ(o.sequence, expect_seq[k]) << s32;
    ++k;
  }
}

TEST(ImuFrames, AssemblesOnlyCompleteSequences) {
  ImuAssembler a(kI);
  ImuSample s;
  can::CanFrame f1[3], f2[3];
  s.sequence = 10;
  s.gyro = Vec3(1, 2, 3);
  encodeImu(s, kI, f1);
  s.sequence = 11;
  s.gyro = Vec3(4, 5, 6);
  encodeImu(s, kI, f2);
  ImuSample o;
  // quat and gyro of 10, then the accel of 10 is lost; 11 arrives in full.
  EXPECT_EQ(a.push(f1[0], o), ImuAssembler::Result::kNone);
  EXPECT_EQ(a.push(f1[1], o), ImuAssembler::Result::kNone);
  EXPECT_EQ(a.push(f2[1], o), ImuAssembler::Result::kNone);
  EXPECT_EQ(a.incomplete(), 1u);
  EXPECT_EQ(a.push(f2[2], o), ImuAssembler::Result::kNone);
  ASSERT_EQ(a.push(f2[0], o), ImuAssembler::Result::kSample);
  EXPECT_NEAR(o.gyro[0], 4.0, 1e-3);  // from sample 11, not a mix with 10
  EXPECT_EQ(o.sequence, 11u);
  // Other frames are ignored; malformed IMU frames counted.
  const uint8_t d[8] = {0};
  EXPECT_EQ(a.push(can::makeFrame(0x55, d, 8), o), ImuAssembler::Result::kIgnored);
  EXPECT_EQ(a.push(can::makeFrame(0x101, d, 8), o), ImuAssembler::Result::kMalformed);
  EXPECT_EQ(a.push(can::makeFrame(0x100, d, 8), o), ImuAssembler::Result::kMalformed);  // zero quaternion
  EXPECT_EQ(a.malformed(), 2u);
  EXPECT_EQ(a.samples(), 1u);
}

TEST(ImuFrames, NonFiniteSampleSentAsNeutral) {
  ImuSample s;
  s.gyro[1] = std::numeric_limits<double>::quiet_NaN();
  s.accel = Vec3(1, 2, 3);
  s.sequence = 3;
  can::CanFrame f[3];
  EXPECT_FALSE(encodeImu(s, kI, f));
  expectBytes(f[0], {0x7F, 0xFC, 0, 0, 0, 0, 0, 3});
  expectBytes(f[1], {0, 0, 0, 0, 0, 0, 3});
  expectBytes(f[2], {0, 0, 0, 0, 0, 0, 3});
}

TEST(ImuFrames, NegativeWIsFlipped) {
  ImuSample s;
  s.orientation = Quat(-0.6, 0.0, 0.8, 0.0);
  can::CanFrame f[3];
  ASSERT_TRUE(encodeImu(s, kI, f));
  ImuFramePayload p;
  ASSERT_EQ(decodeImuFrame(f[0], kI, p), ImuDecodeStatus::kOk);
  EXPECT_NEAR(p.v[0], 0.6, 1e-4);
  EXPECT_NEAR(p.v[2], -0.8, 1e-4);
}

}  // namespace
}  // namespace omnileap::imu
