#include "sweep_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace omnileap::simtool {

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const double rank = std::ceil(p * double(sorted.size()));
  const size_t k = rank < 1.0 ? 0 : std::min(sorted.size() - 1, size_t(rank) - 1);
  return sorted[k];
}

void printSweepSummary(const std::vector<NamedResult>& plan, bool randomized, unsigned long long seed) {
  std::vector<double> all, ok_err, lift, lift_sample;
  int ok = 0, safe = 0, diverged = 0, timed_out = 0, body = 0, over_limit = 0;
  double cmd_ratio = 0.0, applied_ratio = 0.0;
  std::vector<unsigned long long> failed;
  for (const auto& n : plan) {
    const auto& r = n.r;
    const double e = relativeError(r);
    all.push_back(e);
    if (r.success) {
      ++ok;
      ok_err.push_back(e);
    } else {
      failed.push_back(n.has_draw ? n.draw.index : (unsigned long long)(&n - plan.data()));
    }
    safe += r.went_safe;
    diverged += r.diverged;
    timed_out += r.timed_out;
    body += r.body_contact;
    over_limit += r.max_commanded_ratio > 1.0;
    cmd_ratio = std::max(cmd_ratio, r.max_commanded_ratio);
    applied_ratio = std::max(applied_ratio, r.max_torque_ratio);
    if (r.lifted_off) {
      // |v_est - v_true| at lift-off, and the estimator's own share: against
      // the truth at the sample's time stamp.
      const double le = (r.liftoff_v_est - r.liftoff_v_true).norm();
      if (std::isfinite(le)) lift.push_back(le);
      const double ls = (r.liftoff_v_est - r.liftoff_v_true_at_sample).norm();
      if (std::isfinite(ls)) lift_sample.push_back(ls);
    }
  }
  std::sort(all.begin(), all.end());
  std::sort(ok_err.begin(), ok_err.end());
  std::sort(lift.begin(), lift.end());
  std::sort(lift_sample.begin(), lift_sample.end());
  const size_t n = plan.size();
  std::printf("sweep: %d of %zu succeeded (%.1f%%); safe state %d, diverged %d, timed out %d, body contact %d\n", ok, n,
              100.0 * ok / double(n), safe, diverged, timed_out, body);
  std::printf("sweep: landing error / distance (nearest rank), all jumps: median %.1f%%, p90 %.1f%%, max %.1f%%", 100 * percentile(all, 0.5),
              100 * percentile(all, 0.9), 100 * (all.empty() ? 0.0 : all.back()));
  if (!ok_err.empty())
    std::printf("; successes: median %.1f%%, p90 %.1f%%, max %.1f%%", 100 * percentile(ok_err, 0.5),
                100 * percentile(ok_err, 0.9), 100 * ok_err.back());
  std::printf("\nsweep: peak torque / limit over all jumps: commanded %.3f (jumps above 1: %d), applied %.3f\n", cmd_ratio,
              over_limit, applied_ratio);
  if (!lift.empty())
    std::printf("sweep: lift-off velocity error |v_est - v_true| over %zu jumps: median %.4f m/s, p99 %.4f m/s, max %.4f m/s\n",
                lift.size(), percentile(lift, 0.5), percentile(lift, 0.99), lift.back());
  if (!lift_sample.empty())
    std::printf("sweep: the same against the truth at the sensor sample's time stamp: median %.4f m/s, p99 %.4f m/s, max %.4f m/s\n",
                percentile(lift_sample, 0.5), percentile(lift_sample, 0.99), lift_sample.back());
  if (!failed.empty()) {
    std::printf("sweep: failed %s:", randomized ? "draws" : "jumps");
    for (size_t i = 0; i < failed.size() && i < 40; ++i) std::printf(" %llu", failed[i]);
    if (failed.size() > 40) std::printf(" ... (%zu in all)", failed.size());
    if (randomized) std::printf("; rerun one alone: omnileap-sim --replay-draw K --seed %llu", seed);
    std::printf("\n");
  }
}

void printDraw(const hil::RobotDraw& d) {
  auto range = [](const double* v, int n, double& lo, double& hi) {
    lo = *std::min_element(v, v + n);
    hi = *std::max_element(v, v + n);
  };
  double kt_lo, kt_hi, fr_lo, fr_hi, in_lo, in_hi;
  range(d.kt_scale, kNumJoints, kt_lo, kt_hi);
  range(d.joint_friction_scale, kNumJoints, fr_lo, fr_hi);
  range(d.inertia_scale, hil::kNumInertiaLinks, in_lo, in_hi);
  std::printf("draw %llu of seed %llu: command %.1f deg, %.3f m, yaw %.1f deg\n", (unsigned long long)d.index,
              (unsigned long long)d.seed, d.direction_rad * 180.0 / M_PI, d.distance_m, d.yaw_rad * 180.0 / M_PI);
  std::printf("  ground mu %.3f, k_n %.3g N/m, d_n %.1f N s/m; foot radius %.4f m\n", d.mu, d.normal_stiffness,
              d.normal_damping, d.foot_radius);
  std::printf("  mass x%.4f, CoM offset (%.4f, %.4f, %.4f) m, inertia x%.3f..%.3f\n", d.mass_scale, d.com_offset[0],
              d.com_offset[1], d.com_offset[2], in_lo, in_hi);
  std::printf("  torque constant x%.3f..%.3f, joint friction x%.3f..%.3f (per joint in the JSON)\n", kt_lo, kt_hi,
              fr_lo, fr_hi);
  std::printf("  latency: sensors %d, commands %d ticks; IMU noise gyro %.4f rad/s, accel %.4f m/s^2; joint "
              "quantisation %s\n",
              d.sensor_delay_ticks, d.command_delay_ticks, d.gyro_noise_std, d.accel_noise_std,
              d.quantize_joint_sensors ? "on" : "off");
}

}  // namespace omnileap::simtool
