// The dynamic half of the landing WBC: the force QP in its reduced form.
//
// Full problem over z = [delta_fb (6); f (12)]:
//     min  delta' W1 delta + (f - f_ref)' W2 (f - f_ref)
//     s.t. H_fb (vdot_cmd + [delta; 0]) + c_fb = J_fb' f          (6 equalities)
//          friction pyramid and f_min <= f_z <= f_max on stance feet, f = 0 on the others.
// H_fb = the 6 base rows of H, J_fb' = the base rows of the stacked J_i'.
// The equalities give delta explicitly through the base block H_bb = H(0:6, 0:6)
// (symmetric positive definite: the composite inertia of the whole robot):
//     delta = B f - d,   B = H_bb^-1 J_fb',   d = H_bb^-1 (H_fb vdot_cmd + c_fb),
// which leaves a 12-variable QP (1/2 f'Pf + g'f form, objective halved):
//     P = B' W1 B + W2,   g = -(B' W1 d + W2 f_ref),
// with 5 rows per foot (20): stance
//     -inf <= f_x - mu f_z <= 0,   0 <= f_x + mu f_z <= inf,   (same for y),
//     f_min <= f_z <= f_max;
// air: f_x = 0, f_y = 0, f_z = 0 (equalities) and two unbounded rows.
// The equalities of the full problem then hold by construction (to the
// rounding of one 6x6 Cholesky solve). Optionally 12 torque-limit rows are
// appended (torqueMap / addTorqueRows below): a 12 x 32 QP.
#pragma once

#include "control/dynamics/robot_model.hpp"
#include "control/qp/dense_qp.hpp"
#include "omnileap_config.hpp"

namespace omnileap::wbc {

inline constexpr int kQpVars = 3 * kNumLegs;   // 12
inline constexpr int kQpRows = 5 * kNumLegs;   // 20
using ForceQp = qp::QpProblem<kQpVars, kQpRows>;
using ForceQpSolution = qp::QpSolution<kQpVars, kQpRows>;
using Mat6x12 = Eigen::Matrix<double, 6, kQpVars>;
// With the torque-limit rows appended (rows 20..31, one per joint).
inline constexpr int kQpRowsTorque = kQpRows + kNumJoints;  // 32
using TorqueQp = qp::QpProblem<kQpVars, kQpRowsTorque>;
using TorqueQpSolution = qp::QpSolution<kQpVars, kQpRowsTorque>;

// f_ref: m g shared equally (vertical, world frame) over the feet in contact;
// zero when no foot is in contact.
Vec12 referenceForces(double mass, double gravity, const bool contact[kNumLegs]);

// The elimination of delta: B and d from H, c, the foot Jacobians and vdot_cmd.
// Returns false when H_bb is not positive definite (never for a valid model).
bool eliminateBaseRelaxation(const dyn::MatV& H, const dyn::VecV& c, const dyn::Mat3V J[kNumLegs],
                             const dyn::VecV& vdot_cmd, Mat6x12& B, Vec6& d);

// Fills the reduced QP.
void buildForceQp(const Mat6x12& B, const Vec6& d, const Vec12& f_ref, const bool contact[kNumLegs],
                  const config::WbcParams& p, ForceQp& qp);

// The joint torques as a function of the forces after the elimination:
//     tau = H_j (vdot_cmd + [B f - d; 0]) + c_j - J_j' f = tau0 + T f,
//     T = H_jb B - J_j',   tau0 = H_j vdot_cmd + c_j - H_jb d,
// H_j the 12 joint rows of H, H_jb their first 6 columns, J_j' block diagonal
// (foot i moves with leg i's joints only).
void torqueMap(const dyn::MatV& H, const dyn::VecV& c, const dyn::Mat3V J[kNumLegs], const dyn::VecV& vdot_cmd,
               const Mat6x12& B, const Vec6& d, Mat12& T, Vec12& tau0);

// base's 20 rows and objective plus -lim <= tau0 + T f <= lim per joint,
// lim = tau_max (1 - margin).
void addTorqueRows(const ForceQp& base, const Mat12& T, const Vec12& tau0, const double tau_max[kJointsPerLeg],
                   double margin, TorqueQp& qp);

}  // namespace omnileap::wbc
