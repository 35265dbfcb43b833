#include "hil/sim/imu_model.hpp"

#include <cmath>

namespace omnileap::hil {

uint64_t GaussianRng::nextU64() {
  uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double GaussianRng::uniform() {
  // 53 random bits, shifted into (0, 1] so log() below never sees 0.
  return (static_cast<double>(nextU64() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
}

double GaussianRng::normal() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform()));
  const double t = 2.0 * M_PI * uniform();
  spare_ = r * std::sin(t);
  have_spare_ = true;
  return r * std::cos(t);
}

ImuModel::ImuModel(const config::SimImuParams& p) : p_(p), rng_(p.seed) {}

void ImuModel::reset() {
  rng_.reseed(p_.seed);
  sequence_ = 0;
}

Vec3 ImuModel::noise(double stddev) {
  if (stddev <= 0.0) return Vec3::Zero();
  const double x = rng_.normal(), y = rng_.normal(), z = rng_.normal();
  return stddev * Vec3(x, y, z);
}

ImuSample ImuModel::sample(const Quat& orientation, const Vec3& omega_body, const Vec3& a_world) {
  const Vec3 g_vec(0.0, 0.0, -config::kRobot.gravity);
  ImuSample s;
  s.orientation = orientation;
  if (p_.orientation_noise_std > 0.0) {
    // Small body-frame rotation error: q_meas = q_true * exp(n / 2).
    const Vec3 n = noise(p_.orientation_noise_std);
    const double a = n.norm();
    if (a > 0.0) s.orientation = (orientation * Quat(Eigen::AngleAxisd(a, n / a))).normalized();
  }
  s.gyro = omega_body + toVec3(p_.gyro_bias) + noise(p_.gyro_noise_std);
  s.accel = orientation.conjugate() * (a_world - g_vec) + toVec3(p_.accel_bias) + noise(p_.accel_noise_std);
  s.sequence = sequence_++;
  return s;
}

}  // namespace omnileap::hil
