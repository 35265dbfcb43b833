// IMU synthesis from the true body state: orientation (world <- body), gyro
// = body angular velocity in the body frame, accelerometer = specific force
// in the body frame, R^T (a_world - g_vec) with g_vec = (0, 0, -g), so a
// robot at rest reads (0, 0, +g). Optional white noise and constant bias
// (config::SimImuParams, all zero by default); the noise comes from a
// seeded generator, so a run is reproducible bit for bit.
#pragma once

#include <cstdint>

#include "interface/robot_io.hpp"

namespace omnileap::hil {

// splitmix64 + Box-Muller: small, fast, no state beyond two words.
class GaussianRng {
 public:
  explicit GaussianRng(uint64_t seed = 1) { reseed(seed); }
  void reseed(uint64_t seed) {
    state_ = seed;
    have_spare_ = false;
    spare_ = 0.0;
  }
  uint64_t nextU64();
  double uniform();   // (0, 1]
  double normal();    // N(0, 1)

 private:
  uint64_t state_ = 1;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

class ImuModel {
 public:
  explicit ImuModel(const config::SimImuParams& p = config::kSim.imu);
  void reset();  // restarts the noise sequence and the sample counter
  // a_world: acceleration of the IMU (body origin) in the world frame.
  ImuSample sample(const Quat& orientation, const Vec3& omega_body, const Vec3& a_world);

 private:
  Vec3 noise(double stddev);
  config::SimImuParams p_;
  GaussianRng rng_;
  uint32_t sequence_ = 0;
};

}  // namespace omnileap::hil
