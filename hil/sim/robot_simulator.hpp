// The built-in model of the robot: the articulated-body dynamics of
// hil/model driven by the actuator model, pushed by the ground contact and
// read out through a synthetic IMU and the joint sensors (hil/sim/README.md).
//
// One step(cmd, dt) (normally dt = 1 ms, one CAN bus cycle) holds the
// command and runs round(dt / physics_dt) physics steps; each physics step
//   1. evaluates the ground contact of the 4 feet (rolling spheres of
//      the plant robot's leg.foot_radius on the shanks; 0 = point feet), the 8 corners of the trunk box and
//      the 4 knees (contact_model.hpp),
//   2. runs every actuator's PD actuator_substeps times along the joint's
//      motion inside the step and applies the mean (actuator_model.hpp),
//   3. solves the forward dynamics (ABA) and integrates with semi-implicit
//      Euler (hil/model/articulated_body.hpp).
// The plant can differ from the robot the controller is configured for:
// the model is built from the config::Robot passed in (a perturbed copy of
// config::kRobot in the randomised sweeps, hil/closed_loop/robot_draw.hpp),
// and SimConfig adds per-joint torque-constant and friction factors, sensor
// and command latency in whole ticks and the joints' CAN-reply quantisation.
// No heap, no exceptions; same inputs give bit-identical outputs.
#pragma once

#include "interface/robot_io.hpp"
#include "control/dynamics/robot_model.hpp"
#include "control/kinematics/leg_kinematics.hpp"
#include "hil/model/articulated_body.hpp"
#include "hil/model/articulated_body_legs.hpp"
#include "hil/sim/actuator_model.hpp"
#include "hil/sim/contact_model.hpp"
#include "hil/sim/delay_line.hpp"
#include "hil/sim/imu_model.hpp"
#include "hil/sim/joint_reply_quantizer.hpp"

namespace omnileap::hil {

struct SimConfig {
  double physics_dt = config::kSim.physics_dt;          // s
  int actuator_substeps = config::kSim.actuator_substeps;
  // Ground contact (sim_params.hpp).
  double mu = config::kSim.contact.mu;
  double normal_stiffness = config::kSim.contact.normal_stiffness;
  double normal_damping = config::kSim.contact.normal_damping;
  double tangential_stiffness = config::kSim.contact.tangential_stiffness;
  double tangential_damping = config::kSim.contact.tangential_damping;
  bool contacts_enabled = true;        // false: no ground at all (free flight)
  bool body_contact_forces = true;     // trunk/knee points push back (else only detected)
  bool knee_contacts = config::kSim.knee_contacts;
  double knee_radius = config::kSim.knee_radius;
  // Actuators.
  bool joint_friction = true;          // damping + dry friction of kRobot.actuator
  bool voltage_limit = true;           // battery torque-speed limit
  double dry_friction_velocity = config::kSim.dry_friction_velocity;
  // Mechanical end stops at the plant's joint range (limits.q_min/q_max):
  // a spring-damper that only pushes back out, like the ground contact.
  // The real knee folds to 2.8 rad and no further; without the stop a
  // damped model lying on its trunk folds its knees to 3.0-3.3 rad, a
  // posture the real robot cannot take (and the start-up refuses). Inside
  // the range it applies nothing. 500 N m/rad: the knees of a damped robot
  // resting on its trunk lie 0.01-0.03 rad into the stop (fw-soak, seeds 1
  // and 2); with 2 N m s/rad the knee (shank and reflected rotor, ~6e-3
  // kg m^2) stays far inside the stability bound of the 0.5 ms
  // semi-implicit step (omega dt ~0.14).
  bool joint_stops = true;
  double stop_stiffness = 500.0;       // N m / rad
  double stop_damping = 2.0;           // N m s / rad
  // Per joint: true / nominal motor torque constant (actuator_model.hpp) and
  // a factor on the joint's damping and dry friction. 1 = the config's robot.
  Vec12 kt_scale = Vec12::Ones();
  Vec12 joint_friction_scale = Vec12::Ones();
  // Latency in whole step() calls (ticks), 0..kMaxDelayTicks: sensors()
  // returns the sample taken sensor_delay_ticks steps ago, and a command
  // acts command_delay_ticks steps after the step() it was given to.
  int sensor_delay_ticks = 0;
  int command_delay_ticks = 0;
  // sensors().joints as the actuators' CAN replies carry them
  // (joint_reply_quantizer.hpp); false: exact.
  bool quantize_joint_sensors = false;
  // resetStanding().
  double stand_kp = config::kSim.stand_kp;
  double stand_kd = config::kSim.stand_kd;
  double stand_settle_time = config::kSim.stand_settle_time;
  config::SimImuParams imu = config::kSim.imu;
};

inline constexpr int kNumTrunkPoints = 8;

struct ContactReport {
  // Of the last physics step of the last step().
  Vec3 foot_force_world[kNumLegs] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  bool foot_in_contact[kNumLegs] = {false, false, false, false};
  bool foot_sliding[kNumLegs] = {false, false, false, false};
  Vec3 body_force_world = Vec3::Zero();  // sum over trunk corners and knees
  int body_points_in_contact = 0;
  // Min over the feet in contact of mu fn - |ft| (N); +inf without contact.
  double min_friction_margin = 0.0;
  // A trunk corner or a knee was below the ground during the last step():
  // a fall. The latch stays set until the next reset.
  bool body_contact = false;
  bool body_contact_since_reset = false;
};

class RobotSimulator {
 public:
  // The plant is `robot` (masses, inertias, geometry, foot radius,
  // actuators); the controller's config::kRobot is not touched.
  explicit RobotSimulator(const SimConfig& cfg = SimConfig{}, const config::Robot& robot = config::kRobot);

  void reset(const dyn::RobotState& s);   // place the robot; time = 0
  // Standing posture (0, -0.8, 1.6), feet on the ground, then settled for
  // cfg.stand_settle_time under a joint PD (stand_kp, stand_kd); time = 0.
  void resetStanding(double yaw = 0.0);
  // Advance dt (normally 1 ms) under a held command. A joint command with
  // a non-finite field is treated as all-zero (motor off) for that joint.
  void step(const ActuatorCommand& cmd, double dt);

  // Joint q, qd, measured tau; IMU; the time they were taken (with sensor
  // latency k: the sample of k steps ago).
  SensorData sensors() const { return sensor_line_.out(); }
  const dyn::RobotState& truth() const { return state_; }  // for logging/scoring only
  const ContactReport& contacts() const { return report_; }
  double time() const { return time_; }
  const SimConfig& config() const { return cfg_; }
  const dyn::RobotModel& model() const { return model_; }
  const config::Robot& robot() const { return robot_; }
  // World positions of the four feet at the current state (truth, for
  // logging): the closed-form leg kinematics on the joint cos/sin the next
  // physics step uses anyway, so no extra sincos. Equals
  // model().footPositionsWorld(truth()) to rounding.
  void footPositionsWorld(Vec3 p[kNumLegs]) const;
  // Joint torque applied in the last physics step (motor output + friction).
  // The command acted on in the last step() is appliedCommand() (= the
  // command given command_delay_ticks steps earlier).
  const ActuatorCommand& appliedCommand() const { return command_line_.out(); }
  const Vec12& appliedJointTorque() const { return tau_applied_; }
  // True once the state stopped being finite (the integration blew up);
  // from then on step() only advances the time.
  bool diverged() const { return diverged_; }

 private:
  SensorData sample() const;     // the sensors at the current state
  void restartSensorLine();      // history = the current sample
  void physicsStep(const ActuatorCommand& cmd, double h);
  void computeActuators(const ActuatorCommand& cmd, double h);
  void addJointStops();  // the end stops' torque into tau_applied_ (SimConfig::joint_stops)
  // Adds the generalized force of a world-frame force f at body point p_b
  // (moving with leg `leg`'s abad/hip by Jacobian J_leg, or leg < 0: trunk).
  void addPointForce(const Vec3& p_b, const Vec3& f_world, const Mat3& R, int leg, const Mat3& J_leg,
                     dyn::VecV& gen) const;

  SimConfig cfg_;
  config::Robot robot_;
  config::SimContactParams law_;
  dyn::RobotModel model_;
  LegBatchAba aba_{model_};  // the model's lane constants for the four-legs-at-once ABA
  kin::LegParams legs_[kNumLegs];
  ActuatorParams act_[kNumJoints];
  // act_ of joints 4i..4i+3 as SIMD lanes (computeActuators).
  struct ActuatorLanes {
    Eigen::Array<double, 4, 1> tau_max, gear_ratio, kt15, resistance, emf_per_qd, battery_voltage, motor_tau_max,
        damping, dry_friction, dry_friction_velocity, kt_scale;
  };
  ActuatorLanes act_lanes_[kNumJoints / 4];
  Vec3 trunk_points_[kNumTrunkPoints];
  double trunk_reach_ = 0.0;  // farthest trunk corner from the body origin
  double knee_reach_ = 0.0;   // farthest knee surface from its abad joint
  bool any_trunk_contact_ = false;

  dyn::RobotState state_;
  JointTrig trig_;  // = jointTrig(state_.q), kept current by reset() and physicsStep()
  double time_ = 0.0;
  bool diverged_ = false;
  ContactPointState foot_state_[kNumLegs];
  ContactPointState trunk_state_[kNumTrunkPoints];
  ContactPointState knee_state_[kNumLegs];
  ContactReport report_;
  Vec12 tau_measured_ = Vec12::Zero();
  Vec12 tau_applied_ = Vec12::Zero();
  Vec3 accel_world_ = Vec3::Zero();
  ImuModel imu_model_;
  ImuSample imu_;
  JointReplyQuantizer quantizer_;
  DelayLine<SensorData> sensor_line_;
  DelayLine<ActuatorCommand> command_line_;
};

}  // namespace omnileap::hil
