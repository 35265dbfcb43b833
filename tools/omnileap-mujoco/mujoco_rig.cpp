#include "mujoco_rig.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "hil/closed_loop/flight_phases.hpp"

namespace omnileap::mjtool {

namespace {
constexpr double kRad2Deg = 180.0 / M_PI;
double wrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }
bool anyFootDown(const PlantTick& t) {
  for (bool b : t.foot_in_contact)
    if (b) return true;
  return false;
}
}  // namespace

MujocoRig::~MujocoRig() { std::free(storage_); }

bool MujocoRig::init(const MjcfOptions& o, std::string& error) {
  if (!plant_.load(robotMjcf(o), o.mu, error)) return false;
  const size_t align = omnileap_storage_align();
  const size_t size = (omnileap_storage_size() + align - 1) / align * align;
  storage_ = std::aligned_alloc(align, size);
  ctrl_ = storage_ ? omnileap_create(storage_, size) : nullptr;
  if (!ctrl_) {
    error = "omnileap_create failed";
    return false;
  }
  for (int i = 0; i < kNumLegs; ++i) {
    rec_.foot_world[i].setZero();
    rec_.grf[i].setZero();
  }
  return true;
}

omnileap_status MujocoRig::status() const {
  omnileap_status st;
  omnileap_get_status(ctrl_, &st);
  return st;
}

void MujocoRig::resetStanding() {
  plant_.resetStanding();
  plant_.sensors(sensors_);
  const Vec3 p = plant_.position();
  omnileap_reset(ctrl_, &sensors_, p.x(), p.y());
}

void MujocoRig::tick() {
  plant_.sensors(sensors_);
  omnileap_tick(ctrl_, &sensors_, &cmd_);
  plant_.step(cmd_, 1e-3);
  record();
}

void MujocoRig::record() {
  const omnileap_status st = status();
  const Mat3 R = plant_.orientation().toRotationMatrix();
  rec_.t = plant_.time();
  rec_.phase = static_cast<jump::Phase>(st.phase);
  rec_.p_true = plant_.position();
  rec_.v_true = plant_.velocityWorld();
  rec_.p_est = Vec3(st.p_est[0], st.p_est[1], st.p_est[2]);
  rec_.v_est = Vec3(st.v_est[0], st.v_est[1], st.v_est[2]);
  rec_.rpy = hil::rollPitchYaw(R);
  const PlantTick& t = plant_.lastTick();
  for (int i = 0; i < kNumLegs; ++i) {
    rec_.foot_world[i] = plant_.footCentreWorld(i);
    rec_.grf[i] = t.foot_force_world[i];
  }
  for (int j = 0; j < kNumJoints; ++j) {
    rec_.q[j] = plant_.q(j);
    rec_.qd[j] = plant_.qd(j);
    rec_.tau[j] = t.tau_out[j];
    rec_.tau_ff[j] = cmd_.joint[j].tau_ff;
  }
  rec_.body_contact = t.body_contact;
  if (observer_) observer_->onTick(rec_);
}

hil::JumpResult MujocoRig::jump(const jump::JumpCommand& cmd, const hil::JumpTrialParams& p) {
  hil::JumpResult r;
  r.command = cmd;
  r.t_command = plant_.time();
  const Vec3 start = plant_.position();
  const Vec3 feet0 = hil::feetCentre(rec_.foot_world);
  const double yaw0 = hil::rollPitchYaw(plant_.orientation().toRotationMatrix()).z();
  r.commanded = Vec3(cmd.distance_m * std::cos(yaw0 + cmd.direction_rad),
                     cmd.distance_m * std::sin(yaw0 + cmd.direction_rad), cmd.yaw_rad);
  r.accepted = omnileap_jump(ctrl_, cmd.direction_rad, cmd.distance_m, cmd.yaw_rad) == 1;
  if (!r.accepted) return r;
  r.min_friction_margin = std::numeric_limits<double>::infinity();
  hil::FlightPhases phases(p.liftoff_ticks);
  const auto& lim = config::kRobot.limits.tau_max;
  const int jumps_landed0 = status().jumps_landed;
  while (true) {
    tick();
    const double t = plant_.time();
    const PlantTick& c = plant_.lastTick();
    const omnileap_status st = status();
    if (st.phase == OMNILEAP_PHASE_PUSH && r.t_push == 0.0) r.t_push = t;
    for (int j = 0; j < kNumJoints; ++j) {
      const double tc = c.max_abs_tau_cmd[j], a = std::abs(c.tau_out[j]), ff = std::abs(cmd_.joint[j].tau_ff);
      const double l = lim[j % kJointsPerLeg];
      r.peak_abs_tau_cmd[j] = std::max(r.peak_abs_tau_cmd[j], tc);
      hil::noteCommandedRatio(r, tc / l, static_cast<jump::Phase>(st.phase), t - r.t_command);
      r.peak_abs_tau[j] = std::max(r.peak_abs_tau[j], a);
      r.peak_abs_tau_ff[j] = std::max(r.peak_abs_tau_ff[j], ff);
      if (a / l > r.max_torque_ratio) {
        r.max_torque_ratio = a / l;
        r.torque_limit = l;
      }
    }
    if (anyFootDown(c)) r.min_friction_margin = std::min(r.min_friction_margin, c.min_friction_margin);
    if (c.body_contact) r.body_contact = true;
    if (st.phase == OMNILEAP_PHASE_SAFE) r.went_safe = true;
    if (plant_.diverged()) r.diverged = true;
    // Lift-off and touchdown as on the built-in model (hil/closed_loop/flight_phases.hpp).
    const hil::FlightPhases::Stage stage = phases.update(t, anyFootDown(c));
    hil::notePhasePositions(r, stage, phases, rec_, start, feet0);
    r.lifted_off = phases.liftedOff();
    r.t_liftoff = phases.tLiftoff();
    r.touched_down = phases.touchedDown();
    r.t_touchdown = phases.tTouchdown();
    if (stage == hil::FlightPhases::Stage::kFlight) {
      r.apex_abs_m = std::max(r.apex_abs_m, rec_.p_true.z());
    } else if (stage == hil::FlightPhases::Stage::kLanded) {
      r.max_abs_roll_deg = std::max(r.max_abs_roll_deg, std::abs(rec_.rpy.x()) * kRad2Deg);
      r.max_abs_pitch_deg = std::max(r.max_abs_pitch_deg, std::abs(rec_.rpy.y()) * kRad2Deg);
    }
    const bool settled = r.touched_down && t - r.t_touchdown >= p.settle_after_touchdown &&
                         (st.phase == OMNILEAP_PHASE_STAND || st.jumps_landed > jumps_landed0);
    if (settled || r.went_safe || r.diverged) break;
    if (t - r.t_command > p.timeout) {
      r.timed_out = true;
      break;
    }
  }
  const Vec3 pos = plant_.position();
  const Vec3 rpy = hil::rollPitchYaw(plant_.orientation().toRotationMatrix());
  r.t_end = plant_.time();
  r.achieved = Vec3(pos.x() - start.x(), pos.y() - start.y(), wrapAngle(rpy.z() - yaw0));
  r.roll_landing_deg = rpy.x() * kRad2Deg;
  r.pitch_landing_deg = rpy.y() * kRad2Deg;
  r.end_speed = plant_.velocityWorld().norm();
  r.end_rate = plant_.omegaBody().norm();
  r.pushoff_s = r.lifted_off ? r.t_liftoff - r.t_push : 0.0;
  r.flight_s = r.touched_down ? r.t_touchdown - r.t_liftoff : 0.0;
  r.apex_m = r.lifted_off ? r.apex_abs_m - start.z() : 0.0;
  r.clamped = status().command_clamped != 0;
  for (int j = 0; j < kNumJoints; ++j) {
    r.peak_abs_torque = std::max(r.peak_abs_torque, r.peak_abs_tau[j]);
    r.peak_commanded_torque = std::max(r.peak_commanded_torque, r.peak_abs_tau_cmd[j]);
  }
  if (!std::isfinite(r.min_friction_margin)) r.min_friction_margin = 0.0;
  r.success = hil::jumpSucceeded(r, p);
  return r;
}

}  // namespace omnileap::mjtool
