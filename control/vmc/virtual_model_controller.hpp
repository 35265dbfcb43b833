// Virtual model controller of the push phase (paper Sec. III-B): a PD on the
// single rigid body gives the desired wrench, a 12x20 QP distributes it over
// the feet in contact as ground reaction forces, and the joint torques are
// tau = -J^T R^T f plus a Cartesian PD on each foot.
//
// Conventions:
//  - f (f_world) is the force of the GROUND ON THE ROBOT at each foot, world
//    frame, legs FR, FL, RR, RL: a standing robot has f_z > 0. The leg must
//    push the ground with -f, hence tau_ff = -J^T R^T f (J body-frame foot
//    Jacobian, R world<-body).
//  - BodyState / VmcReference: R world<-body, p and v of the body origin
//    (the SRB "CoM") in the world frame, omega in the body frame.
//  - Wrenches are [force; moment about the body origin], world frame.
//  - Attitude error e_R = log(R^T R_ref)^vee (restoring sign; see body_pd.hpp).
//
// Outcomes (VmcStatus):
//  - kOk: the QP was solved; f is its answer clipped exactly into the cone
//    (a round-off-sized change).
//  - kQpFallback: the QP failed (status not optimal, a non-finite answer or
//    one outside the cone by more than kVmcExtra.qp_feasibility_tolerance):
//    f is N_force split evenly over the feet in contact, clipped into the
//    cone. qp_status says why.
//  - kBadInput: a NaN/Inf input or an attitude that is not a rotation: every
//    output is zero (zero torque), qp_status = kBadInput.
// With no foot in contact the QP is not solved: f = 0, qp_status = kOptimal,
// status kOk, and the torques are the Cartesian PD alone.
//
// No heap, no exceptions; one instance per robot (it keeps the QP workspace
// and the touchdown point of each stance foot for the Cartesian P term).
#pragma once

#include <cstdint>

#include "interface/types.hpp"
#include "control/kinematics/leg_kinematics.hpp"
#include "control/qp/dense_qp.hpp"
#include "control/vmc/body_pd.hpp"
#include "control/vmc/foot_pd.hpp"
#include "control/vmc/grf_qp.hpp"
#include "omnileap_config.hpp"

namespace omnileap::vmc {

struct BodyState {
  Mat3 R = Mat3::Identity();           // world <- body
  Vec3 p = Vec3::Zero();               // world
  Vec3 v = Vec3::Zero();               // world
  Vec3 omega_body = Vec3::Zero();      // body frame
};

struct VmcReference {
  Vec3 p = Vec3::Zero();               // world, from the planner
  Vec3 v = Vec3::Zero();               // world, from the planner
  Mat3 R = Mat3::Identity();           // attitude reference, world <- body
  Vec3 omega_body = Vec3::Zero();      // reference angular rate, its own body frame
  // Planner acceleration, world. The paper feeds none forward (Sec. III-B);
  // it is added scaled by kVmcExtra.accel_feedforward (0 = the paper).
  Vec3 a = Vec3::Zero();
};

struct VmcInput {
  BodyState body;
  VmcReference ref;
  Vec12 q = Vec12::Zero();             // joint angles (robot_io.hpp conventions)
  Vec12 qd = Vec12::Zero();
  bool contact[4] = {true, true, true, true};  // FR, FL, RR, RL
};

enum class VmcStatus : uint8_t { kOk, kQpFallback, kBadInput };
const char* toString(VmcStatus s);  // "ok", "qp_fallback", "bad_input"

struct VmcOutput {
  Vec12 f_world = Vec12::Zero();          // ground on robot, world frame
  Vec12 tau = Vec12::Zero();              // joint torque command, N m
  Vec12 tau_ff = Vec12::Zero();           // the -J^T R^T f part of tau
  Vec6 wrench_desired = Vec6::Zero();     // N
  Vec6 wrench_achieved = Vec6::Zero();    // M f
  Vec3 a_ref = Vec3::Zero();              // CoM PD output, world
  Vec3 wdot_ref = Vec3::Zero();           // attitude PD output, body frame
  qp::QpStatus qp_status = qp::QpStatus::kBadInput;
  int qp_iterations = 0;
  VmcStatus status = VmcStatus::kBadInput;
};

class VirtualModelController {
 public:
  // Gains from config::kVmc, config::kSrb (and kVmcExtra).
  VirtualModelController();
  VirtualModelController(const config::VmcParams& vmc, const config::SrbModel& srb,
                         const config::VmcExtraParams& extra = config::kVmcExtra);

  VmcStatus compute(const VmcInput& in, VmcOutput& out);

  // Forgets the stance feet's touchdown points (call at the start of a push).
  void reset();

  // The QP of the last compute() with a foot in contact (for tests/tools).
  const GrfQpProblem& lastProblem() const { return problem_; }
  const GrfQpSolution& lastSolution() const { return solution_; }
  const GrfQpWeights& weights() const { return weights_; }
  const BodyPdGains& bodyGains() const { return body_gains_; }
  const CartesianGains& cartesianGains() const { return cartesian_; }

 private:
  bool inputValid(const VmcInput& in) const;
  // Caps the horizontal part of a_ref at extra_.horizontal_friction_fraction
  // * mu * (g + a_z) (zero when the vertical demand is below free fall).
  void capHorizontalDemand(Vec3& a_ref) const;

  BodyPdGains body_gains_;
  GrfQpWeights weights_;
  CartesianGains cartesian_;
  config::VmcExtraParams extra_;
  Vec3 com_offset_;  // extra_.com_offset_body: the moments' reference point, body frame
  kin::LegParams legs_[4];

  qp::DenseQpSolver<kGrfVars, kGrfRows> solver_;
  GrfQpProblem problem_;
  GrfQpSolution solution_;
  bool bounds_contact_[4] = {false, false, false, false};
  bool bounds_valid_ = false;

  Vec3 anchor_world_[4];     // touchdown point of each stance foot
  bool anchored_[4] = {false, false, false, false};
};

}  // namespace omnileap::vmc
