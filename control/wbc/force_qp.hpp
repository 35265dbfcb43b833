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
// rounding of one 6x6 Cholesky solve).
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

}  // namespace omnileap::wbc
