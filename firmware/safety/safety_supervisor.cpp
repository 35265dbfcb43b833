#include "firmware/safety/safety_supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace omnileap::fw {

const char* faultName(uint32_t bits) {
  // Causes before their consequences: a lost adapter or a bus-off bus also
  // times out its motors, an overrunning stage may starve the estimator.
  if (bits & kFaultAdapterLost) return "adapter lost";
  if (bits & kFaultBusOff) return "bus-off";
  if (bits & kFaultOverrun) return "stage overrun";
  if (bits & kFaultMotorTimeout) return "motor reply timeout";
  if (bits & kFaultImuStale) return "IMU stale";
  if (bits & kFaultImuImplausible) return "IMU implausible";
  if (bits & kFaultBadCommand) return "non-finite command";
  if (bits & kFaultControllerSafe) return "controller SAFE";
  return "none";
}

SafetySupervisor::SafetySupervisor(const config::SafetyParams& p, const config::JointLimits& lim)
    : p_(p), bounds_(safetyBounds(p, lim)) {
  omnileap::dampedCommand(out_, bounds_, p_.safe_kd);
}

void SafetySupervisor::arm(int64_t tick) {
  armed_ = true;
  arm_tick_ = tick;
}

uint32_t SafetySupervisor::faultsAndWhere(const IoHealth& h, bool controller_safe, int& joint, int& bus) const {
  uint32_t f = kFaultNone;
  joint = -1;
  bus = -1;
  if (controller_safe) f |= kFaultControllerSafe;
  // Bus-off or loss of any bus carrying a motor or the IMU (a lost bus named first).
  for (int b = 0; b < kIoBuses; ++b) {
    const bool used = b < config::kNumCanBuses || b == config::kImuCan.bus;
    if (!used || !h.bus_lost[b]) continue;
    f |= kFaultAdapterLost;
    if (bus < 0) bus = b;
  }
  for (int b = 0; b < kIoBuses; ++b) {
    const bool used = b < config::kNumCanBuses || b == config::kImuCan.bus;
    if (!used || !h.bus_off[b]) continue;
    f |= kFaultBusOff;
    if (bus < 0) bus = b;
  }
  if (!armed_) return f;
  for (int j = 0; j < kNumJoints; ++j) {
    const int64_t since = h.last_reply_tick[j] > arm_tick_ ? h.last_reply_tick[j] : arm_tick_;
    if (h.tick - since > p_.motor_reply_timeout_ticks) {
      f |= kFaultMotorTimeout;
      if (joint < 0) joint = j;
    }
  }
  const int64_t imu_since = h.last_imu_tick > arm_tick_ ? h.last_imu_tick : arm_tick_;
  if (h.tick - imu_since > p_.imu_timeout_ticks) f |= kFaultImuStale;
  if (h.last_imu_tick >= 0) {
    const ImuSample& s = h.imu;
    const double n = s.orientation.norm();
    const bool finite = std::isfinite(n) && s.gyro.allFinite() && s.accel.allFinite();
    // The accelerometer beyond max_accel is its saturation: a fault once it
    // has stayed there for accel_over_samples consecutive samples (a
    // touchdown impact is a sample or two; kImuLimits).
    if (!finite || std::fabs(n - 1.0) > p_.imu.max_quat_norm_error || s.gyro.cwiseAbs().maxCoeff() > p_.imu.max_gyro ||
        accelOverRun(h) >= std::max(1, p_.imu.accel_over_samples))
      f |= kFaultImuImplausible;
  }
  return f;
}

int SafetySupervisor::accelOverRun(const IoHealth& h) const {
  if (h.last_imu_tick < 0) return 0;
  if (h.last_imu_tick == accel_sample_tick_) return accel_over_run_;  // this sample is counted already
  const bool over = !(h.imu.accel.cwiseAbs().maxCoeff() <= p_.imu.max_accel);
  return over ? accel_over_run_ + 1 : 0;
}

uint32_t SafetySupervisor::faults(const IoHealth& h, bool controller_safe) const {
  int j, b;
  return faultsAndWhere(h, controller_safe, j, b);
}

void SafetySupervisor::latch(uint32_t bits, int64_t tick, int joint) {
  if (bits == kFaultNone) return;
  if (!safe_) {
    safe_ = true;
    first_cause_ = bits;
    safe_tick_ = tick;
    fault_joint_ = joint;
  }
  causes_ |= bits;
}

uint32_t SafetySupervisor::update(const IoHealth& h, bool controller_safe, const ActuatorCommand* cmd) {
  int joint = -1, bus = -1;
  uint32_t f = faultsAndWhere(h, controller_safe, joint, bus);
  if (cmd) {
    for (const JointCommand& c : cmd->joint) {
      if (!(std::isfinite(c.q_ref) && std::isfinite(c.qd_ref) && std::isfinite(c.kp) && std::isfinite(c.kd) &&
            std::isfinite(c.tau_ff))) {
        f |= kFaultBadCommand;
        break;
      }
    }
  }
  if (h.last_imu_tick >= 0 && h.last_imu_tick != accel_sample_tick_) {
    accel_over_run_ = accelOverRun(h);
    accel_sample_tick_ = h.last_imu_tick;
  }
  const bool was_safe = safe_;
  latch(f, h.tick, joint);
  if (!was_safe && safe_) fault_bus_ = bus;
  return f;
}

const ActuatorCommand& SafetySupervisor::filter(const ActuatorCommand& in) {
  if (safe_) {
    omnileap::dampedCommand(out_, bounds_, p_.safe_kd);
    limit_ = LimitReport{};
    return out_;
  }
  out_ = in;
  limit_ = omnileap::limitCommand(out_, bounds_, p_.safe_kd);
  return out_;
}

bool SafetySupervisor::clearSafe(const IoHealth& h, bool controller_safe) {
  if (faults(h, controller_safe) != kFaultNone) return false;
  safe_ = false;
  causes_ = 0;
  first_cause_ = 0;
  safe_tick_ = -1;
  fault_joint_ = -1;
  fault_bus_ = -1;
  return true;
}

}  // namespace omnileap::fw
