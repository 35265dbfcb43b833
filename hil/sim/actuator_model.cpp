#include "hil/sim/actuator_model.hpp"

#include <cmath>

namespace omnileap::hil {

namespace {
inline double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }
}  // namespace

ActuatorParams actuatorParamsForJoint(int joint, const config::Robot& r) {
  const int k = joint % kJointsPerLeg;
  ActuatorParams a;
  a.gear_ratio = r.actuator.gear_ratio[k];
  a.motor_kt = r.actuator.motor_kt;
  a.resistance = r.actuator.motor_resistance;
  a.battery_voltage = r.actuator.battery_voltage;
  a.motor_tau_max = r.actuator.motor_tau_max;
  a.tau_max = r.limits.tau_max[k];
  a.damping = r.actuator.joint_damping;
  a.dry_friction = r.actuator.joint_dry_friction;
  a.dry_friction_velocity = config::kSim.dry_friction_velocity;
  return a;
}

double motorOutputTorque(const ActuatorParams& a, double tau_cmd, double qd) {
  const double tau = clamp(tau_cmd, -a.tau_max, a.tau_max);
  if (!a.voltage_limit) return tau;
  const double tau_motor = tau / a.gear_ratio;
  // Torque constant of the q-axis current of a 3-phase motor: 1.5 KT;
  // back-EMF line constant 2 KT (Cheetah-Software's convention for KT).
  const double emf = 2.0 * a.motor_kt * a.kt_scale * a.gear_ratio * qd;
  const double v_needed = tau_motor / (1.5 * a.motor_kt) * a.resistance + emf;
  // Common case, the battery can drive the current: the request is met
  // exactly (up to the motor's own torque limit).
  if (std::fabs(v_needed) <= a.battery_voltage && std::fabs(tau_motor) <= a.motor_tau_max) return tau;
  const double v = clamp(v_needed, -a.battery_voltage, a.battery_voltage);
  const double tau_motor_out = clamp(1.5 * a.motor_kt * (v - emf) / a.resistance, -a.motor_tau_max, a.motor_tau_max);
  return a.gear_ratio * tau_motor_out;
}

double availableTorque(const ActuatorParams& a, double sign, double qd) {
  return std::fabs(motorOutputTorque(a, sign * 1e9, qd));
}

double jointFriction(const ActuatorParams& a, double qd) {
  return -a.damping * qd - a.dry_friction * std::tanh(qd / a.dry_friction_velocity);
}

}  // namespace omnileap::hil
