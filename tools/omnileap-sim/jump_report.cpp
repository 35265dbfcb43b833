#include "jump_report.hpp"

#include <cmath>
#include <cstdio>

namespace omnileap::simtool {

double relativeError(const hil::JumpResult& r) {
  const double d = r.commanded.head<2>().norm();
  const double e = (r.achieved.head<2>() - r.commanded.head<2>()).norm();
  return d > 1e-9 ? e / d : e;
}

void printTable(const std::vector<NamedResult>& results) {
  std::printf(
      "\n%-12s %6s %7s %7s %7s %7s %6s %6s %6s %6s %6s %7s %9s %6s %6s %5s %s\n", "direction", "cmd_m", "ach_x",
      "ach_y", "err_%", "yaw_dg", "push_s", "fly_s", "apex_m", "tau_pk", "cmd/lim", "tau_lim", "fric_marg", "roll",
      "pitch", "body", "result");
  for (const auto& n : results) {
    const auto& r = n.r;
    std::printf("%-12s %6.3f %7.3f %7.3f %7.1f %7.1f %6.3f %6.3f %6.3f %6.1f %7.3f %7.1f %9.1f %6.1f %6.1f %5s %s%s\n",
                n.direction.c_str(), r.command.distance_m, r.achieved.x(), r.achieved.y(), 100.0 * relativeError(r),
                r.achieved.z() * 180.0 / M_PI, r.pushoff_s, r.flight_s, r.apex_m, r.peak_abs_torque,
                r.max_commanded_ratio, r.torque_limit, r.min_friction_margin, r.max_abs_roll_deg, r.max_abs_pitch_deg,
                r.body_contact ? "yes" : "no", r.success ? "success" : "FAIL", r.clamped ? " (clamped)" : "");
  }
  std::printf("fric_marg: min over the jump of mu*fn - |ft| (N), feet in contact. 0.0 = a foot reached the friction\n"
              "  cone and slid: every jump does so at lift-off (the last foot leaves with fn ~ 0) and for a few ms of\n"
              "  the touch-down impact; push-off and stance stay inside the cone (per-tick forces: grf_* in the CSV).\n");
  printSuccessLine(results);
}

void printSuccessLine(const std::vector<NamedResult>& results) {
  int ok = 0;
  for (const auto& n : results) ok += n.r.success;
  std::printf("%d of %zu jumps succeeded\n", ok, results.size());
}

namespace {
// A JSON number: %.<prec>f, or null for NaN/Inf (which JSON cannot hold).
std::string J(double v, int prec) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}
const char* B(bool b) { return b ? "true" : "false"; }
void writeArray(FILE* f, const char* name, const double* v, int n, const char* fmt) {
  std::fprintf(f, "\"%s\": [", name);
  for (int i = 0; i < n; ++i) {
    if (i) std::fprintf(f, ", ");
    std::fprintf(f, fmt, v[i]);
  }
  std::fprintf(f, "]");
}

// Every parameter of the draw, at full precision (%.17g), so the plant can
// be rebuilt from the JSON alone; --replay-draw rebuilds it from seed+index.
void writeDraw(FILE* f, const hil::RobotDraw& d) {
  std::fprintf(f, "   \"draw\": {\"seed\": %llu, \"index\": %llu, \"randomized\": %s,\n",
               (unsigned long long)d.seed, (unsigned long long)d.index, d.randomized ? "true" : "false");
  std::fprintf(f, "     \"direction_rad\": %.17g, \"distance_m\": %.17g, \"yaw_rad\": %.17g,\n", d.direction_rad,
               d.distance_m, d.yaw_rad);
  std::fprintf(f, "     \"mu\": %.17g, \"normal_stiffness\": %.17g, \"normal_damping\": %.17g, \"foot_radius\": %.17g,\n",
               d.mu, d.normal_stiffness, d.normal_damping, d.foot_radius);
  std::fprintf(f, "     \"mass_scale\": %.17g, ", d.mass_scale);
  writeArray(f, "com_offset", d.com_offset, 3, "%.17g");
  std::fprintf(f, ", ");
  writeArray(f, "inertia_scale_body_abad_hip_knee_rotor", d.inertia_scale, hil::kNumInertiaLinks, "%.17g");
  std::fprintf(f, ",\n     ");
  writeArray(f, "kt_scale", d.kt_scale, kNumJoints, "%.17g");
  std::fprintf(f, ",\n     ");
  writeArray(f, "joint_friction_scale", d.joint_friction_scale, kNumJoints, "%.17g");
  std::fprintf(f, ",\n     \"sensor_delay_ticks\": %d, \"command_delay_ticks\": %d, \"gyro_noise_std\": %.17g, "
               "\"accel_noise_std\": %.17g, \"imu_seed\": %llu, \"quantize_joint_sensors\": %s},\n",
               d.sensor_delay_ticks, d.command_delay_ticks, d.gyro_noise_std, d.accel_noise_std,
               (unsigned long long)d.imu_seed, d.quantize_joint_sensors ? "true" : "false");
}

}  // namespace

void writeJson(FILE* f, const std::vector<NamedResult>& results) {
  std::fprintf(f, "[\n");
  const char* joints[12] = {"FR_abad", "FR_hip", "FR_knee", "FL_abad", "FL_hip", "FL_knee",
                            "RR_abad", "RR_hip", "RR_knee", "RL_abad", "RL_hip", "RL_knee"};
  for (size_t k = 0; k < results.size(); ++k) {
    const auto& n = results[k];
    const auto& r = n.r;
    std::fprintf(f, "  {\"direction\": \"%s\", \"direction_deg\": %s, \"distance_m\": %s,\n", n.direction.c_str(),
                 J(n.direction_deg, 3).c_str(), J(r.command.distance_m, 4).c_str());
    std::fprintf(f, "   \"commanded\": {\"x\": %s, \"y\": %s, \"yaw\": %s},\n", J(r.commanded.x(), 5).c_str(),
                 J(r.commanded.y(), 5).c_str(), J(r.commanded.z(), 5).c_str());
    std::fprintf(f, "   \"achieved\": {\"x\": %s, \"y\": %s, \"yaw\": %s},\n", J(r.achieved.x(), 5).c_str(),
                 J(r.achieved.y(), 5).c_str(), J(r.achieved.z(), 5).c_str());
    if (n.has_draw) writeDraw(f, n.draw);
    std::fprintf(f, "   \"error_rel\": %s, \"success\": %s, \"clamped\": %s,\n", J(relativeError(r), 4).c_str(),
                 B(r.success), B(r.clamped));
    std::fprintf(f,
                 "   \"takeoff_time_s\": %s, \"pushoff_s\": %s, \"flight_s\": %s, \"apex_m\": %s, \"apex_abs_m\": %s,\n",
                 J(r.t_liftoff, 4).c_str(), J(r.pushoff_s, 4).c_str(), J(r.flight_s, 4).c_str(), J(r.apex_m, 4).c_str(),
                 J(r.apex_abs_m, 4).c_str());
    std::fprintf(f, "   \"liftoff_v_est\": [%s, %s, %s], \"liftoff_v_true\": [%s, %s, %s],\n",
                 J(r.liftoff_v_est.x(), 5).c_str(), J(r.liftoff_v_est.y(), 5).c_str(), J(r.liftoff_v_est.z(), 5).c_str(),
                 J(r.liftoff_v_true.x(), 5).c_str(), J(r.liftoff_v_true.y(), 5).c_str(), J(r.liftoff_v_true.z(), 5).c_str());
    std::fprintf(f, "   \"liftoff_v_true_at_sample\": [%s, %s, %s],\n", J(r.liftoff_v_true_at_sample.x(), 5).c_str(),
                 J(r.liftoff_v_true_at_sample.y(), 5).c_str(), J(r.liftoff_v_true_at_sample.z(), 5).c_str());
    std::fprintf(f, "   \"body_at_liftoff\": [%s, %s], \"body_at_touchdown\": [%s, %s], \"feet_at_touchdown\": [%s, %s],\n",
                 J(r.body_at_liftoff.x(), 5).c_str(), J(r.body_at_liftoff.y(), 5).c_str(),
                 J(r.body_at_touchdown.x(), 5).c_str(), J(r.body_at_touchdown.y(), 5).c_str(),
                 J(r.feet_at_touchdown.x(), 5).c_str(), J(r.feet_at_touchdown.y(), 5).c_str());
    std::fprintf(f, "   \"accel_clipped_samples\": %d, \"accel_over_max_run\": %d,\n", r.accel_clipped_samples,
                 r.accel_over_max_run);
    std::fprintf(f, "   \"peak_abs_torque\": %s, \"torque_limit\": %s, \"max_torque_ratio\": %s,\n",
                 J(r.peak_abs_torque, 3).c_str(), J(r.torque_limit, 1).c_str(), J(r.max_torque_ratio, 4).c_str());
    std::fprintf(f, "   \"peak_commanded_torque\": %s, \"max_commanded_ratio\": %s, \"max_commanded_phase\": \"%s\", \"max_commanded_t\": %s,\n",
                 J(r.peak_commanded_torque, 3).c_str(), J(r.max_commanded_ratio, 4).c_str(),
                 jump::toString(r.max_commanded_phase), J(r.max_commanded_t, 4).c_str());
    std::fprintf(f, "   \"peak_abs_torque_per_joint\": {");
    for (int j = 0; j < 12; ++j)
      std::fprintf(f, "%s\"%s\": {\"tau\": %s, \"tau_ff\": %s, \"tau_cmd\": %s, \"limit\": %s}", j ? ", " : "",
                   joints[j], J(r.peak_abs_tau[j], 3).c_str(), J(r.peak_abs_tau_ff[j], 3).c_str(),
                   J(r.peak_abs_tau_cmd[j], 3).c_str(), J(config::kRobot.limits.tau_max[j % 3], 1).c_str());
    std::fprintf(f, "},\n");
    std::fprintf(f, "   \"min_friction_margin_n\": %s, \"body_contact\": %s,\n", J(r.min_friction_margin, 3).c_str(),
                 B(r.body_contact));
    std::fprintf(f,
                 "   \"roll_landing_deg\": %s, \"pitch_landing_deg\": %s, \"max_abs_roll_deg\": %s, \"max_abs_pitch_deg\": %s,\n",
                 J(r.roll_landing_deg, 3).c_str(), J(r.pitch_landing_deg, 3).c_str(), J(r.max_abs_roll_deg, 3).c_str(),
                 J(r.max_abs_pitch_deg, 3).c_str());
    std::fprintf(f,
                 "   \"end_speed\": %s, \"end_rate\": %s, \"lifted_off\": %s, \"touched_down\": %s, \"went_safe\": %s, \"timed_out\": %s}%s\n",
                 J(r.end_speed, 4).c_str(), J(r.end_rate, 4).c_str(), B(r.lifted_off), B(r.touched_down), B(r.went_safe),
                 B(r.timed_out), k + 1 < results.size() ? "," : "");
  }
  std::fprintf(f, "]\n");
}

}  // namespace omnileap::simtool
