// The robot in MuJoCo as the controller's plant: the generated MJCF
// (mjcf_model.hpp) stepped at its timestep, the motor law (motor_law.hpp)
// evaluated at every physics step on the joint state of that step, and the
// controller's sensors read from MuJoCo's sensors.
//
// Each physics step is mj_step1 (positions, velocities, collisions and the
// position/velocity sensors of the current state), the motor law on that
// state written to ctrl, then mj_step2 (forces, accelerometer, integration);
// the split is what lets the torque depend on the state of the same step
// without a second mj_forward. Invariant between steps: mj_step1 has run
// for the current state, so sensors() reads encoders, orientation and gyro
// of the current instant; the accelerometer is that of the last step2, one
// physics step (0.5 ms) old.
#pragma once

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>

#include "control/capi/omnileap_c.h"
#include "hil/sim/actuator_model.hpp"
#include "interface/types.hpp"
#include "motor_law.hpp"
#include "mjcf_model.hpp"

namespace omnileap::mjtool {

// What one controller tick showed of the plant's truth (scoring, logs).
struct PlantTick {
  bool foot_in_contact[kNumLegs] = {false, false, false, false};  // last physics step
  Vec3 foot_force_world[kNumLegs] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // on the foot
  double min_friction_margin = std::numeric_limits<double>::infinity();  // N, mu fn - |ft| over steps and feet
  bool body_contact = false;  // trunk or a knee touched the floor in any physics step
  double max_abs_tau_cmd[kNumJoints] = {};  // |kp (q_ref - q) + kd (qd_ref - qd) + tau_ff| over the steps
  double tau_out[kNumJoints] = {};          // motor output of the last physics step
};

class MujocoPlant {
 public:
  MujocoPlant() = default;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;
  ~MujocoPlant() { release(); }

  // Builds the model from MJCF text (through MuJoCo's in-memory file
  // system); false with MuJoCo's message in `error`.
  bool load(const std::string& xml, double mu, std::string& error) {
    release();
    std::unique_ptr<mjVFS> vfs(new mjVFS);
    mj_defaultVFS(vfs.get());
    const char* name = "omnileap_robot.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, int(xml.size())) != 0) {
      error = "MuJoCo's in-memory file system refused the MJCF";
      return false;
    }
    std::memcpy(vfs->filedata[vfs->nfile - 1], xml.data(), xml.size());
    char err[1000] = "";
    m_ = mj_loadXML(name, vfs.get(), err, sizeof err);
    mj_deleteVFS(vfs.get());
    if (!m_) {
      error = std::string("MuJoCo could not load the generated MJCF: ") + err;
      return false;
    }
    d_ = mj_makeData(m_);
    mu_ = mu;
    floor_ = mj_name2id(m_, mjOBJ_GEOM, "floor");
    for (int leg = 0; leg < kNumLegs; ++leg) foot_geom_[leg] = mj_name2id(m_, mjOBJ_GEOM, footGeomName(leg).c_str());
    for (int j = 0; j < kNumJoints; ++j) {
      const int jid = mj_name2id(m_, mjOBJ_JOINT, jointName(j).c_str());
      qadr_[j] = m_->jnt_qposadr[jid];
      vadr_[j] = m_->jnt_dofadr[jid];
      act_[j] = mj_name2id(m_, mjOBJ_ACTUATOR, jointName(j).c_str());
      qsens_[j] = sensorAdr(("q_" + jointName(j)).c_str());
      qdsens_[j] = sensorAdr(("qd_" + jointName(j)).c_str());
      params_[j] = hil::actuatorParamsForJoint(j);
    }
    quat_sens_ = sensorAdr("imu_quat");
    gyro_sens_ = sensorAdr("imu_gyro");
    accel_sens_ = sensorAdr("imu_accel");
    return true;
  }

  const mjModel* model() const { return m_; }
  const mjData* data() const { return d_; }
  double time() const { return d_->time; }
  double mu() const { return mu_; }
  const hil::ActuatorParams& actuator(int j) const { return params_[j]; }
  const PlantTick& lastTick() const { return tick_; }
  // The state stopped being finite, or MuJoCo reset it after a bad
  // acceleration (mjWARN_BADQACC): the run is void.
  bool diverged() const { return diverged_; }

  // Standing posture config::kStandJoint with the foot spheres on the floor,
  // settled for settle_s under a joint PD (the built-in model's stand_kp,
  // stand_kd), then time = 0.
  void resetStanding(double settle_s = config::kSim.stand_settle_time) {
    mj_resetData(m_, d_);
    const double r = m_->geom_size[3 * foot_geom_[0]];
    d_->qpos[2] = standHeightAboveFootPoints() + r;
    for (int j = 0; j < kNumJoints; ++j) d_->qpos[qadr_[j]] = config::kStandJoint[j % kJointsPerLeg];
    diverged_ = false;
    mj_forward(m_, d_);
    omnileap_command hold;
    for (int j = 0; j < kNumJoints; ++j)
      hold.joint[j] = {config::kStandJoint[j % kJointsPerLeg], 0.0, config::kSim.stand_kp, config::kSim.stand_kd, 0.0};
    const int n = int(std::lround(settle_s / 1e-3));
    for (int i = 0; i < n; ++i) step(hold, 1e-3);
    d_->time = 0.0;
    mj_forward(m_, d_);
  }

  // The controller's sensors: encoders and IMU from MuJoCo's sensors, the
  // measured torque = the motor output of the last physics step.
  void sensors(omnileap_sensors& s) const {
    s.time = d_->time;
    const mjtNum* sd = d_->sensordata;
    for (int j = 0; j < kNumJoints; ++j) {
      s.q[j] = sd[qsens_[j]];
      s.qd[j] = sd[qdsens_[j]];
      s.tau[j] = tick_.tau_out[j];
    }
    for (int k = 0; k < 4; ++k) s.quat_wxyz[k] = sd[quat_sens_ + k];
    for (int k = 0; k < 3; ++k) {
      s.gyro[k] = sd[gyro_sens_ + k];
      s.accel[k] = sd[accel_sens_ + k];
    }
  }

  // One controller tick of dt under a held command: round(dt / timestep)
  // physics steps, the motor law at each.
  void step(const omnileap_command& cmd, double dt) {
    tick_ = PlantTick{};
    const int n = std::max(1, int(std::lround(dt / m_->opt.timestep)));
    for (int i = 0; i < n && !diverged_; ++i) {
      for (int j = 0; j < kNumJoints; ++j) {
        const MotorTorque t = motorLaw(cmd.joint[j], d_->qpos[qadr_[j]], d_->qvel[vadr_[j]], params_[j]);
        d_->ctrl[act_[j]] = t.output;
        tick_.tau_out[j] = t.output;
        tick_.max_abs_tau_cmd[j] = std::max(tick_.max_abs_tau_cmd[j], std::abs(t.commanded));
      }
      mj_step2(m_, d_);
      readContacts();  // forces of this step (before step1 recomputes the contacts)
      if (d_->warning[mjWARN_BADQACC].number > 0 || !stateFinite()) {
        diverged_ = true;
        break;
      }
      mj_step1(m_, d_);
    }
  }

  // Truth of the trunk (scoring and logs only; the controller never sees it).
  Vec3 position() const { return Vec3(d_->qpos[0], d_->qpos[1], d_->qpos[2]); }
  Quat orientation() const { return Quat(d_->qpos[3], d_->qpos[4], d_->qpos[5], d_->qpos[6]).normalized(); }
  Vec3 velocityWorld() const { return Vec3(d_->qvel[0], d_->qvel[1], d_->qvel[2]); }  // free joint: world frame
  Vec3 omegaBody() const { return Vec3(d_->qvel[3], d_->qvel[4], d_->qvel[5]); }      // free joint: body frame
  Vec3 footCentreWorld(int leg) const {
    const mjtNum* p = d_->geom_xpos + 3 * foot_geom_[leg];
    return Vec3(p[0], p[1], p[2]);
  }
  double footRadius() const { return m_->geom_size[3 * foot_geom_[0]]; }
  double q(int j) const { return d_->qpos[qadr_[j]]; }
  double qd(int j) const { return d_->qvel[vadr_[j]]; }

 private:
  int sensorAdr(const char* name) const { return m_->sensor_adr[mj_name2id(m_, mjOBJ_SENSOR, name)]; }
  bool stateFinite() const {
    for (int i = 0; i < m_->nq; ++i)
      if (!std::isfinite(d_->qpos[i])) return false;
    for (int i = 0; i < m_->nv; ++i)
      if (!std::isfinite(d_->qvel[i])) return false;
    return true;
  }
  int footOf(int geom) const {
    for (int leg = 0; leg < kNumLegs; ++leg)
      if (foot_geom_[leg] == geom) return leg;
    return -1;
  }
  void readContacts() {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      tick_.foot_in_contact[leg] = false;
      tick_.foot_force_world[leg].setZero();
    }
    for (int i = 0; i < d_->ncon; ++i) {
      const mjContact& c = d_->contact[i];
      const bool floor1 = c.geom1 == floor_;
      const int other = floor1 ? c.geom2 : c.geom1;
      if (!floor1 && c.geom2 != floor_) continue;
      const int leg = footOf(other);
      if (leg < 0) {
        tick_.body_contact = true;
        continue;
      }
      mjtNum f[6];
      mj_contactForce(m_, d_, i, f);
      // f is in the contact frame (rows of c.frame: normal, tangents) and
      // acts on geom2; the normal points from geom1 to geom2.
      Vec3 fw = Vec3::Zero();
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) fw[k] += c.frame[3 * r + k] * f[r];
      if (!floor1) fw = -fw;
      tick_.foot_in_contact[leg] = true;
      tick_.foot_force_world[leg] += fw;
      const double margin = mu_ * f[0] - std::hypot(f[1], f[2]);
      tick_.min_friction_margin = std::min(tick_.min_friction_margin, margin);
    }
  }
  void release() {
    if (d_) mj_deleteData(d_);
    if (m_) mj_deleteModel(m_);
    d_ = nullptr;
    m_ = nullptr;
  }

  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  double mu_ = 0.6;
  int floor_ = -1;
  int foot_geom_[kNumLegs] = {-1, -1, -1, -1};
  int qadr_[kNumJoints] = {}, vadr_[kNumJoints] = {}, act_[kNumJoints] = {};
  int qsens_[kNumJoints] = {}, qdsens_[kNumJoints] = {};
  int quat_sens_ = 0, gyro_sens_ = 0, accel_sens_ = 0;
  hil::ActuatorParams params_[kNumJoints];
  PlantTick tick_;
  bool diverged_ = false;
};

}  // namespace omnileap::mjtool
