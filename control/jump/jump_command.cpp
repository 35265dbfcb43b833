#include "control/jump/jump_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace omnileap::jump {

namespace {

// The largest s such that s * |u| fits inside the box half-widths (hx, hy).
double alongBox(double ux, double uy, double hx, double hy) {
  const double ax = std::abs(ux), ay = std::abs(uy);
  double s = 1e9;
  if (ax > 1e-12) s = std::min(s, hx / ax);
  if (ay > 1e-12) s = std::min(s, hy / ay);
  return s;
}

double flightTime(double vz) { return 2.0 * vz / config::kRobot.gravity; }

// Seconds of take-off speed the body travels beyond its touchdown point: the
// flight phase places the feet raibert_gain * v ahead, and the stance
// re-centres the body over them (valid while that shift is under the cap,
// i.e. for every speed inside Table I's box).
double restAfterTouchdown() { return config::kFlight.raibert_gain; }

}  // namespace

double reachAlong(double direction_rad, double vz) {
  const auto& T = config::kTakeoff;
  const double ux = std::cos(direction_rad), uy = std::sin(direction_rad);
  const double p_max = alongBox(ux, uy, T.p_max.x, T.p_max.y);
  const double v_max = alongBox(ux, uy, T.v_max.x, T.v_max.y);
  return p_max + v_max * (flightTime(vz) + restAfterTouchdown());
}

TakeoffTarget mapJumpCommand(const JumpCommand& cmd) {
  TakeoffTarget t;
  if (!std::isfinite(cmd.direction_rad) || !std::isfinite(cmd.distance_m) || !std::isfinite(cmd.yaw_rad) ||
      cmd.distance_m < 0.0)
    return t;
  const auto& T = config::kTakeoff;
  const auto& J = config::kJump;
  const double vz = std::clamp(J.takeoff_vz, T.v_min.z, T.v_max.z);
  t.flight_time = flightTime(vz);
  const double ux = std::cos(cmd.direction_rad), uy = std::sin(cmd.direction_rad);
  const double p_max = alongBox(ux, uy, T.p_max.x, T.p_max.y);
  const double v_max = alongBox(ux, uy, T.v_max.x, T.v_max.y);
  const double t_eff = t.flight_time + restAfterTouchdown();
  t.reach_m = p_max + v_max * t_eff;
  double d = cmd.distance_m;
  if (d > t.reach_m) {
    d = t.reach_m;
    t.clamped = true;
  }
  const double a = p_max / t.reach_m;
  const double p = a * d;
  const double v = (1.0 - a) * d / t_eff;
  t.dp = Vec3(p * ux, p * uy, std::clamp(J.takeoff_dz, T.p_min.z, T.p_max.z));
  t.landing = Vec3(d * ux, d * uy, 0.0);
  t.v = Vec3(v * ux, v * uy, vz);
  t.a = Vec3(0.0, 0.0, std::clamp(J.takeoff_az, T.a_min.z, T.a_max.z));
  // Yaw: the same split between the push and the flight.
  t.max_yaw = J.max_push_yaw + J.max_takeoff_yaw_rate * t.flight_time;
  double yaw = cmd.yaw_rad;
  if (std::abs(yaw) > t.max_yaw) {
    yaw = std::copysign(t.max_yaw, yaw);
    t.clamped = true;
  }
  const double ay = J.max_push_yaw / t.max_yaw;
  t.push_yaw = ay * yaw;
  t.takeoff_yaw_rate = (1.0 - ay) * yaw / t.flight_time;
  t.valid = true;
  return t;
}

bool validateJumpCommand(const JumpCommand& cmd, char* why, size_t cap) {
  constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
  constexpr double kFullTurn = 2.0 * 3.14159265358979323846;
  const double deg = cmd.direction_rad * kRadToDeg, yaw_deg = cmd.yaw_rad * kRadToDeg;
  if (!std::isfinite(cmd.direction_rad) || !std::isfinite(cmd.distance_m) || !std::isfinite(cmd.yaw_rad)) {
    std::snprintf(why, cap, "not a finite number (direction %g deg, distance %g m, yaw %g deg)", deg, cmd.distance_m,
                  yaw_deg);
    return false;
  }
  if (std::abs(cmd.direction_rad) > kFullTurn + 1e-12) {
    std::snprintf(why, cap, "direction %.4g deg is outside -360..360 deg", deg);
    return false;
  }
  if (cmd.distance_m < 0.0) {
    std::snprintf(why, cap, "distance %.4g m must be >= 0", cmd.distance_m);
    return false;
  }
  // The take-off v_z and the yaw limit of mapJumpCommand: what is accepted here is never clamped there.
  const double vz = std::clamp(config::kJump.takeoff_vz, config::kTakeoff.v_min.z, config::kTakeoff.v_max.z);
  const double reach = reachAlong(cmd.direction_rad, vz);
  if (cmd.distance_m > reach + 1e-12) {
    std::snprintf(why, cap, "%.4g m at %.1f deg is beyond Table I's reach in that direction (%.3f m)", cmd.distance_m,
                  deg, reach);
    return false;
  }
  const double max_yaw = config::kJump.max_push_yaw + config::kJump.max_takeoff_yaw_rate * flightTime(vz);
  if (std::abs(cmd.yaw_rad) > max_yaw + 1e-12) {
    std::snprintf(why, cap, "yaw %.4g deg is beyond the reachable +-%.1f deg", yaw_deg, max_yaw * kRadToDeg);
    return false;
  }
  return true;
}

}  // namespace omnileap::jump
