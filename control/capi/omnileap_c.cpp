// The C interface: a thin shell over jump::JumpController. The controller is
// constructed in place in the caller's storage; nothing allocates.
#include "control/capi/omnileap_c.h"

#include <cstdint>
#include <new>

#include "control/jump/jump_controller.hpp"

using namespace omnileap;

struct omnileap_controller {
  jump::JumpController ctrl;
};

namespace {
SensorData toSensors(const omnileap_sensors& s) {
  SensorData d;
  d.time = s.time;
  for (int j = 0; j < kNumJoints; ++j) {
    d.joints.q[j] = s.q[j];
    d.joints.qd[j] = s.qd[j];
    d.joints.tau[j] = s.tau[j];
  }
  d.imu.orientation = Quat(s.quat_wxyz[0], s.quat_wxyz[1], s.quat_wxyz[2], s.quat_wxyz[3]);
  d.imu.gyro = Vec3(s.gyro[0], s.gyro[1], s.gyro[2]);
  d.imu.accel = Vec3(s.accel[0], s.accel[1], s.accel[2]);
  return d;
}
}  // namespace

extern "C" {

size_t omnileap_storage_size(void) { return sizeof(omnileap_controller); }
size_t omnileap_storage_align(void) { return alignof(omnileap_controller); }

omnileap_controller* omnileap_create(void* storage, size_t size) {
  if (!storage || size < sizeof(omnileap_controller) ||
      reinterpret_cast<std::uintptr_t>(storage) % alignof(omnileap_controller) != 0)
    return nullptr;
  return ::new (storage) omnileap_controller();
}

void omnileap_reset(omnileap_controller* c, const omnileap_sensors* s, double x, double y) {
  if (c && s) c->ctrl.reset(toSensors(*s), x, y);
}

int omnileap_jump(omnileap_controller* c, double direction_rad, double distance_m, double yaw_rad) {
  if (!c) return 0;
  return c->ctrl.command({direction_rad, distance_m, yaw_rad}) ? 1 : 0;
}

double omnileap_reach(double direction_rad) {
  return jump::mapJumpCommand({direction_rad, 0.0, 0.0}).reach_m;
}

double omnileap_max_yaw(double direction_rad) {
  return jump::mapJumpCommand({direction_rad, 0.0, 0.0}).max_yaw;
}

int omnileap_tick(omnileap_controller* c, const omnileap_sensors* s, omnileap_command* out) {
  if (!c || !s || !out) return OMNILEAP_PHASE_SAFE;
  ActuatorCommand cmd;
  c->ctrl.tick(toSensors(*s), cmd);
  for (int j = 0; j < kNumJoints; ++j) {
    out->joint[j].q_ref = cmd.joint[j].q_ref;
    out->joint[j].qd_ref = cmd.joint[j].qd_ref;
    out->joint[j].kp = cmd.joint[j].kp;
    out->joint[j].kd = cmd.joint[j].kd;
    out->joint[j].tau_ff = cmd.joint[j].tau_ff;
  }
  return int(c->ctrl.status().phase);
}

void omnileap_get_status(const omnileap_controller* c, omnileap_status* out) {
  if (!c || !out) return;
  const jump::ControllerStatus& st = c->ctrl.status();
  out->phase = int(st.phase);
  out->safe_reason = int(st.safe_reason);
  out->command_clamped = st.command_clamped ? 1 : 0;
  out->jumps_started = st.jumps_started;
  out->jumps_landed = st.jumps_landed;
  const est::EstimatedState& e = c->ctrl.estimate();
  for (int k = 0; k < 3; ++k) {
    out->p_est[k] = e.p[k];
    out->v_est[k] = e.v[k];
  }
}

const char* omnileap_phase_name(int phase) {
  if (phase < 0 || phase > OMNILEAP_PHASE_SAFE) return "?";
  return jump::toString(static_cast<jump::Phase>(phase));
}

const char* omnileap_safe_reason_name(int reason) {
  return jump::toString(static_cast<jump::SafeReason>(reason));
}

}  // extern "C"
