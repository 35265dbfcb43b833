// Drives the built-in model with the controller through the C interface
// only (control/capi/omnileap_c.h + build/lib/libomnileap.a): what a MuJoCo,
// Gazebo or Isaac bridge would do every 1 ms. One forward jump; exits 0 when
// the robot landed and stands.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "control/capi/omnileap_c.h"
#include "hil/sim/robot_simulator.hpp"
#include "platform/output_file.hpp"
#include "platform/parse_number.hpp"

namespace {
// The storage the controller lives in: static, no heap.
alignas(64) unsigned char g_storage[1 << 16];

void toC(const omnileap::SensorData& s, omnileap_sensors& c) {
  c.time = s.time;
  for (int j = 0; j < OMNILEAP_NUM_JOINTS; ++j) {
    c.q[j] = s.joints.q[j];
    c.qd[j] = s.joints.qd[j];
    c.tau[j] = s.joints.tau[j];
  }
  c.quat_wxyz[0] = s.imu.orientation.w();
  c.quat_wxyz[1] = s.imu.orientation.x();
  c.quat_wxyz[2] = s.imu.orientation.y();
  c.quat_wxyz[3] = s.imu.orientation.z();
  for (int k = 0; k < 3; ++k) {
    c.gyro[k] = s.imu.gyro[k];
    c.accel[k] = s.imu.accel[k];
  }
}
}  // namespace

int main(int argc, char** argv) {
  omnileap::platform::captureStdoutErrors("capi-example");
  double distance = 0.15, direction_deg = 0.0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::printf(
          "usage: capi-example [DIR_DEG DIST_M]\n"
          "  one jump of the built-in model driven through the C interface\n"
          "  (default: 0 deg, 0.15 m)\n"
          "exit status: 0 the jump landed and the robot stands, 1 the jump was refused\n"
          "             or did not land standing, 2 usage error or the C library's\n"
          "             storage is larger than this program's buffer\n");
      return 0;
    }
  }
  if (argc != 1 && argc != 3) {
    std::fprintf(stderr, "capi-example: expected no arguments or DIR_DEG DIST_M (try --help)\n");
    return 2;
  }
  if (argc == 3) {
    // The one strict number parser: the whole value, finite, in range.
    char m[omnileap::platform::kNumMessageCap];
    const auto e1 = omnileap::platform::parseReal(argv[1], -360.0, 360.0, direction_deg);
    if (e1 != omnileap::platform::NumError::kOk) {
      std::fprintf(stderr, "capi-example: %s (try --help)\n",
                   omnileap::platform::realMessage(m, sizeof m, "DIR_DEG", argv[1], -360.0, 360.0, e1));
      return 2;
    }
    const auto e2 = omnileap::platform::parseReal(argv[2], 0.0, 10.0, distance);
    if (e2 != omnileap::platform::NumError::kOk) {
      std::fprintf(stderr, "capi-example: %s (try --help)\n",
                   omnileap::platform::realMessage(m, sizeof m, "DIST_M", argv[2], 0.0, 10.0, e2));
      return 2;
    }
  }
  if (omnileap_storage_size() > sizeof g_storage) {
    std::fprintf(stderr, "storage too small: need %zu\n", omnileap_storage_size());
    return 2;
  }
  omnileap_controller* c = omnileap_create(g_storage, sizeof g_storage);
  if (!c) return 2;
  static omnileap::hil::RobotSimulator sim;
  sim.resetStanding();
  omnileap_sensors s;
  omnileap_command cmd;
  toC(sim.sensors(), s);
  omnileap_reset(c, &s, 0.0, 0.0);
  int last_phase = -1;
  for (int tick = 0; tick < 3500; ++tick) {
    if (tick == 200 && !omnileap_jump(c, direction_deg * M_PI / 180, distance, 0.0)) {
      std::fprintf(stderr, "jump refused\n");
      return 1;
    }
    toC(sim.sensors(), s);
    const int phase = omnileap_tick(c, &s, &cmd);
    if (phase != last_phase) {
      std::printf("t = %.3f s  %s\n", s.time, omnileap_phase_name(phase));
      last_phase = phase;
    }
    omnileap::ActuatorCommand a;
    for (int j = 0; j < OMNILEAP_NUM_JOINTS; ++j)
      a.joint[j] = {cmd.joint[j].q_ref, cmd.joint[j].qd_ref, cmd.joint[j].kp, cmd.joint[j].kd, cmd.joint[j].tau_ff};
    sim.step(a, 0.001);
  }
  omnileap_status st;
  omnileap_get_status(c, &st);
  const auto& truth = sim.truth();
  std::printf("landed %d jump(s); body at (%.3f, %.3f, %.3f) m, estimate (%.3f, %.3f, %.3f); phase %s\n",
              st.jumps_landed, truth.position.x(), truth.position.y(), truth.position.z(), st.p_est[0], st.p_est[1],
              st.p_est[2], omnileap_phase_name(st.phase));
  const bool ok = st.jumps_landed == 1 && st.phase == OMNILEAP_PHASE_STAND && !sim.contacts().body_contact_since_reset;
  return omnileap::platform::finishStdout("capi-example", ok ? 0 : 1);
}
