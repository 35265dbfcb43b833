// The IMU plausibility limits (config::kImuLimits, one source for the
// controller's input guard and the firmware supervisor) can trip on what
// actually arrives: a sample just above a limit, encoded into the IMU's CAN
// frames (drivers/imu) and decoded again, trips both the guard and the
// supervisor on every axis and sign; just below trips neither. A limit
// beyond the wire's full scale would fail the "above" half: no frame could
// carry a value above it.
#include <gtest/gtest.h>

#include "control/jump/input_guard.hpp"
#include "drivers/imu/imu_frames.hpp"
#include "firmware/safety/safety_supervisor.hpp"

namespace omnileap {
namespace {

const auto& kLim = config::kImuLimits;
const auto& kWire = config::kImuCan;

// A sample through the wire: encodeImu -> three frames -> ImuAssembler.
ImuSample throughCan(const ImuSample& s) {
  can::CanFrame f[3];
  EXPECT_TRUE(imu::encodeImu(s, kWire, f));
  imu::ImuAssembler a(kWire);
  ImuSample out;
  EXPECT_EQ(a.push(f[0], out), imu::ImuAssembler::Result::kNone);
  EXPECT_EQ(a.push(f[1], out), imu::ImuAssembler::Result::kNone);
  EXPECT_EQ(a.push(f[2], out), imu::ImuAssembler::Result::kSample);
  return out;
}

ImuSample atRest() {
  ImuSample s;
  s.accel = Vec3(0, 0, 9.81);
  return s;
}

SensorData standingWith(const ImuSample& imu) {
  SensorData d;
  for (int leg = 0; leg < kNumLegs; ++leg)
    for (int j = 0; j < kJointsPerLeg; ++j) d.joints.q[kJointsPerLeg * leg + j] = config::kStandJoint[j];
  d.imu = imu;
  return d;
}

fw::IoHealth healthyWith(const ImuSample& imu) {
  fw::IoHealth h;
  h.tick = 10;
  for (int64_t& t : h.last_reply_tick) t = h.tick;
  h.last_imu_tick = h.tick;
  h.imu = imu;
  return h;
}

// Two quantisation steps either side of the limit: clearly on one side once decoded.
constexpr double kGyroStep = 2.0 * config::kImuCan.gyro_range / imu::kInt16Scale;
constexpr double kAccelStep = 2.0 * config::kImuCan.accel_range / imu::kInt16Scale;

TEST(ImuLimits, OneSourceInsideTheWireRange) {
  EXPECT_LT(kLim.max_gyro, kWire.gyro_range);
  EXPECT_LT(kLim.max_accel, kWire.accel_range);
  // The firmware's limits are the controller's.
  EXPECT_EQ(config::kSafety.imu.max_gyro, kLim.max_gyro);
  EXPECT_EQ(config::kSafety.imu.max_accel, kLim.max_accel);
  EXPECT_EQ(config::kSafety.imu.max_quat_norm_error, kLim.max_quat_norm_error);
}

// The supervisor fed `n` consecutive samples (ticks 10, 11, ...): its faults
// at the last one.
uint32_t faultsAfter(const ImuSample& s, int n) {
  fw::SafetySupervisor sup;
  sup.arm(0);
  uint32_t f = 0;
  for (int k = 0; k < n; ++k) {
    fw::IoHealth h = healthyWith(s);
    h.tick += k;
    for (int64_t& t : h.last_reply_tick) t = h.tick;
    h.last_imu_tick = h.tick;
    f = sup.update(h, false);
  }
  return f;
}

// For each axis and sign: a sample one step over `limit` on the wire (after
// encode and decode) trips the controller's guard with `reason` and, held
// for `samples` consecutive samples, the supervisor (samples - 1 do not);
// one step under trips neither.
void checkLimitOnEveryAxis(Vec3 ImuSample::*field, double limit, double step, jump::SafeReason reason, int samples = 1) {
  fw::SafetySupervisor sup;
  sup.arm(0);
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {1.0, -1.0}) {
      ImuSample above = atRest(), below = atRest();
      (above.*field)[axis] = sign * (limit + step);
      (below.*field)[axis] = sign * (limit - step);
      const ImuSample a = throughCan(above), b = throughCan(below);
      ASSERT_GT(std::abs((a.*field)[axis]), limit) << axis;
      ASSERT_LT(std::abs((b.*field)[axis]), limit) << axis;
      EXPECT_EQ(jump::checkSensors(standingWith(a)), reason) << axis << " " << sign;
      EXPECT_EQ(jump::checkSensors(standingWith(b)), jump::SafeReason::kNone) << axis << " " << sign;
      if (samples == 1) {
        EXPECT_EQ(sup.faults(healthyWith(a), false), uint32_t(fw::kFaultImuImplausible)) << axis << " " << sign;
      } else {
        EXPECT_EQ(faultsAfter(a, samples - 1), uint32_t(fw::kFaultNone)) << axis << " " << sign;
      }
      EXPECT_EQ(faultsAfter(a, samples), uint32_t(fw::kFaultImuImplausible)) << axis << " " << sign;
      EXPECT_EQ(sup.faults(healthyWith(b), false), uint32_t(fw::kFaultNone)) << axis << " " << sign;
      EXPECT_EQ(faultsAfter(b, samples + 5), uint32_t(fw::kFaultNone)) << axis << " " << sign;
    }
}

TEST(ImuLimits, GyroJustAboveTripsGuardAndSupervisorJustBelowDoesNot) {
  checkLimitOnEveryAxis(&ImuSample::gyro, kLim.max_gyro, kGyroStep, jump::SafeReason::kGyroOutOfRange);
}

TEST(ImuLimits, AccelJustAboveTripsGuardAndSupervisorJustBelowDoesNot) {
  checkLimitOnEveryAxis(&ImuSample::accel, kLim.max_accel, kAccelStep, jump::SafeReason::kAccelOutOfRange,
                        kLim.accel_over_samples);
}

}  // namespace
}  // namespace omnileap
