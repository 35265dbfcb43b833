#include "hil/closed_loop/robot_draw.hpp"

#include <cmath>

#include "control/jump/jump_command.hpp"

namespace omnileap::hil {

namespace {

// The draw's own stream: splitmix64 (GaussianRng) seeded from (seed, index)
// through two splitmix rounds, so neighbouring indices and seeds give
// unrelated streams.
GaussianRng drawStream(uint64_t seed, uint64_t index) {
  GaussianRng a(seed ^ 0xD1B54A32D192ED03ULL);
  const uint64_t s = a.nextU64();
  GaussianRng b(s ^ (index * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL));
  return GaussianRng(b.nextU64());
}

// Uniform in [lo, hi] (uniform() is in (0, 1]).
double uniformIn(GaussianRng& g, DrawRange r) { return std::fmin(r.hi, r.lo + (r.hi - r.lo) * g.uniform()); }
double logUniformIn(GaussianRng& g, DrawRange r) {
  return std::fmin(r.hi, r.lo * std::exp(std::log(r.hi / r.lo) * g.uniform()));
}

void scale(config::M3& I, double s) {
  for (auto& row : I.m)
    for (double& v : row) v *= s;
}

void scaleLink(config::LinkInertia& l, double mass_scale, double inertia_scale) {
  l.mass *= mass_scale;
  scale(l.inertia, mass_scale * inertia_scale);
}

}  // namespace

double robotMass(const config::Robot& r) {
  return r.body.mass + kNumLegs * (r.abad.mass + r.hip.mass + r.knee.mass) + kNumJoints * r.rotor.mass;
}

RobotDraw nominalDraw(double direction_rad, double distance_m, double yaw_rad) {
  RobotDraw d;
  d.direction_rad = direction_rad;
  d.distance_m = distance_m;
  d.yaw_rad = yaw_rad;
  d.mu = config::kSim.contact.mu;
  d.normal_stiffness = config::kSim.contact.normal_stiffness;
  d.normal_damping = config::kSim.contact.normal_damping;
  d.foot_radius = config::kRobot.leg.foot_radius;
  d.gyro_noise_std = config::kSim.imu.gyro_noise_std;
  d.accel_noise_std = config::kSim.imu.accel_noise_std;
  d.imu_seed = config::kSim.imu.seed;
  return d;
}

RobotDraw drawRobot(uint64_t seed, uint64_t index) {
  const DrawRanges& R = kDrawRanges;
  GaussianRng g = drawStream(seed, index);
  RobotDraw d;
  d.seed = seed;
  d.index = index;
  d.randomized = true;
  // The fields are drawn in declaration order; a new field goes last so the
  // draws of existing sweeps keep their values.
  d.direction_rad = -M_PI + 2.0 * M_PI * (1.0 - g.uniform());  // [-pi, pi)
  const double reach = jump::reachAlong(d.direction_rad, config::kJump.takeoff_vz);
  d.distance_m = uniformIn(g, DrawRange{R.min_distance, reach});
  const double max_yaw = jump::mapJumpCommand({d.direction_rad, d.distance_m, 0.0}).max_yaw;
  d.yaw_rad = uniformIn(g, DrawRange{-max_yaw, max_yaw});
  d.mu = uniformIn(g, R.mu);
  d.normal_stiffness = logUniformIn(g, R.normal_stiffness);
  d.normal_damping = logUniformIn(g, R.normal_damping);
  d.foot_radius = uniformIn(g, R.foot_radius);
  d.mass_scale = uniformIn(g, R.mass_scale);
  for (double& c : d.com_offset) c = uniformIn(g, R.com_offset);
  for (double& s : d.inertia_scale) s = uniformIn(g, R.inertia_scale);
  for (double& s : d.kt_scale) s = uniformIn(g, R.kt_scale);
  for (double& s : d.joint_friction_scale) s = logUniformIn(g, R.joint_friction_scale);
  const uint64_t n_delays = uint64_t(R.max_delay_ticks + 1);
  d.sensor_delay_ticks = int(g.nextU64() % n_delays);
  d.command_delay_ticks = int(g.nextU64() % n_delays);
  d.gyro_noise_std = R.gyro_noise_std;
  d.accel_noise_std = R.accel_noise_std;
  d.imu_seed = g.nextU64();
  d.quantize_joint_sensors = true;
  return d;
}

config::Robot plantRobot(const RobotDraw& d) {
  config::Robot r = config::kRobot;
  r.leg.foot_radius = d.foot_radius;
  const double* is = d.inertia_scale;
  scaleLink(r.body, d.mass_scale, is[kInertiaBody]);
  scaleLink(r.abad, d.mass_scale, is[kInertiaAbad]);
  scaleLink(r.hip, d.mass_scale, is[kInertiaHip]);
  scaleLink(r.knee, d.mass_scale, is[kInertiaKnee]);
  r.rotor.mass *= d.mass_scale;
  scale(r.rotor.inertia_spin_z, d.mass_scale * is[kInertiaRotor]);
  // Shift the trunk's CoM so the whole robot's moves by com_offset: the
  // trunk is m_body / M of the mass.
  if (d.com_offset[0] != 0.0 || d.com_offset[1] != 0.0 || d.com_offset[2] != 0.0) {
    const double k = robotMass(r) / r.body.mass;
    r.body.com.x += k * d.com_offset[0];
    r.body.com.y += k * d.com_offset[1];
    r.body.com.z += k * d.com_offset[2];
  }
  return r;
}

SimConfig plantSimConfig(const RobotDraw& d) {
  SimConfig c;
  c.mu = d.mu;
  c.normal_stiffness = d.normal_stiffness;
  c.normal_damping = d.normal_damping;
  for (int j = 0; j < kNumJoints; ++j) {
    c.kt_scale[j] = d.kt_scale[j];
    c.joint_friction_scale[j] = d.joint_friction_scale[j];
  }
  c.sensor_delay_ticks = d.sensor_delay_ticks;
  c.command_delay_ticks = d.command_delay_ticks;
  c.quantize_joint_sensors = d.quantize_joint_sensors;
  c.imu.gyro_noise_std = d.gyro_noise_std;
  c.imu.accel_noise_std = d.accel_noise_std;
  c.imu.seed = d.imu_seed;
  return c;
}

}  // namespace omnileap::hil
