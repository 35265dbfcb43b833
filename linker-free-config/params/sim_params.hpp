// Parameters of the sim module (hil/sim/: contact, actuators, integrator,
// IMU of the built-in model), types and Mini Cheetah defaults, in namespace
// omnileap::config. Owned by that module; see module_params.hpp and
// hil/sim/README.md for why each number is what it is.
#pragma once

#include "linker-free-config/params/config_types.hpp"

namespace omnileap::config {

// Penalty contact of one point with the flat ground z = 0.
//  normal:     fn = max(0, k_n * depth - d_n * vz)
//  tangential: a spring-damper anchored where the point touched down,
//              ft = -k_t (p - anchor) - d_t v, capped at mu * fn (the anchor
//              is dragged along while the cap is hit: Coulomb sliding).
struct SimContactParams {
  double normal_stiffness;      // N/m
  double normal_damping;        // N s/m
  double tangential_stiffness;  // N/m
  double tangential_damping;    // N s/m
  double mu;                    // Coulomb friction coefficient
};

// IMU error model, all off (zero) by default. White noise is drawn per
// sample from a deterministic generator seeded with `seed`.
struct SimImuParams {
  double gyro_noise_std;         // rad/s, per axis
  double accel_noise_std;        // m/s^2, per axis
  double orientation_noise_std;  // rad, small-angle per axis
  V3 gyro_bias;                  // rad/s, constant
  V3 accel_bias;                 // m/s^2, constant
  unsigned long long seed;
};

struct SimParams {
  double physics_dt;            // s, one articulated-body step
  int actuator_substeps;        // PD evaluations per physics step
  SimContactParams contact;
  double dry_friction_velocity; // rad/s, tanh(qd / this) smoothing of dry friction
  double knee_radius;           // m, knee contact sphere (0: a point)
  bool knee_contacts;           // knees take part in body-contact detection
  double stand_kp;              // N m/rad, PD resetStanding() settles with
  double stand_kd;              // N m s/rad
  double stand_settle_time;     // s
  SimImuParams imu;
};

// physics_dt 0.5 ms with 4 PD sub-steps (actuator PD evaluated at 8 kHz).
// The damping is explicit, so h * d / m_eff < 2 must hold for the lightest
// foot direction (~0.03 kg of lower leg + reflected rotor): tangential
// damping 250 N s/m oscillated at the step's Nyquist rate, 50 is stable for
// joint gains up to kp 500 / kd 5 (hil/sim/README.md). Normal 1e5 N/m: a
// standing foot sinks ~0.22 mm. mu 0.6 is inside the 0.5..0.8 range of
// rubber feet on concrete/carpet, above the controllers' assumed 0.5.
constexpr SimParams makeSim() {
  SimParams p{};
  p.physics_dt = 0.5e-3;
  p.actuator_substeps = 4;
  p.contact.normal_stiffness = 1.0e5;
  p.contact.normal_damping = 100.0;
  p.contact.tangential_stiffness = 5.0e4;
  p.contact.tangential_damping = 25.0;
  p.contact.mu = 0.6;
  p.dry_friction_velocity = 0.1;
  p.knee_radius = 0.0;
  p.knee_contacts = true;
  p.stand_kp = 80.0;
  p.stand_kd = 3.0;
  p.stand_settle_time = 1.5;
  p.imu.gyro_noise_std = 0.0;
  p.imu.accel_noise_std = 0.0;
  p.imu.orientation_noise_std = 0.0;
  p.imu.gyro_bias = V3{0.0, 0.0, 0.0};
  p.imu.accel_bias = V3{0.0, 0.0, 0.0};
  p.imu.seed = 0x5eedULL;
  return p;
}
inline constexpr SimParams kSim = makeSim();

}  // namespace omnileap::config
