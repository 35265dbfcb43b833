// The ground-reaction-force QP of the virtual model controller (paper
// Sec. III-B, eq. 4-5), as a 12-variable, 20-row dense QP.
//
// Variables f = [f_FR; f_FL; f_RR; f_RL], world-frame forces of the ground
// on the robot at each foot (N).
//
// Cost  (M f - N)' Q (M f - N) + tau' Rw tau,   tau_i = -J_i^T R^T f_i
//   M = [I I I I; [r_1]x .. [r_4]x] (6x12), r_i = foot i minus the body
//   origin in world axes; Q = diag(Table I Q); Rw = blockdiag_i diag(Table I R)
//   over (abad, hip, knee); J_i the body-frame foot Jacobian; R world<-body.
//   As 1/2 f'Hf + g'f (+ the constant N'QN, left out):
//     H = 2 (M'QM + blockdiag_i K_i W K_i'),  K_i = R J_i,  W = diag(R_diag)
//     g = -2 M'Q N
//   M'QM has 3x3 blocks Qf + [r_i]x' Qm [r_j]x (Qf, Qm the force and moment
//   halves of Q), which is how it is built: 10 distinct blocks, no 6x12
//   product.
//
// Rows 5i .. 5i+4 for foot i (flat ground, normal +z, mu from Table I):
//   5i+0: fx - mu fz <= 0      5i+1: fx + mu fz >= 0
//   5i+2: fy - mu fz <= 0      5i+3: fy + mu fz >= 0
//   5i+4: f_min <= fz <= f_max            (foot in contact)
//         0     <= fz <= 0                (foot not in contact)
// With fz = 0 the four pyramid rows force fx = fy = 0, so a swing foot's
// force is exactly zero. For such a foot the H rows/columns and g entries are
// replaced by a decoupled diag(2 Qf) block and 0: on the feasible set
// (f_i = 0) the objective is unchanged, so the optimum is the same, and the
// solver sees a better-conditioned H. The problem always has a feasible point
// when some foot is in contact (fx = fy = 0, fz = f_min), so "infeasible"
// from the solver means a numerical failure, handled by the fallback.
#pragma once

#include "interface/types.hpp"
#include "control/qp/dense_qp.hpp"

namespace omnileap::vmc {

inline constexpr int kGrfVars = 12;
inline constexpr int kGrfRows = 20;
using GrfQpProblem = qp::QpProblem<kGrfVars, kGrfRows>;
using GrfQpSolution = qp::QpSolution<kGrfVars, kGrfRows>;
using Mat6x12 = Eigen::Matrix<double, 6, 12>;

struct GrfQpWeights {
  Vec3 Q_force;    // Q diagonal, force rows (x, y, z)
  Vec3 Q_moment;   // Q diagonal, moment rows
  Vec3 R_torque;   // per-leg joint-torque weights (abad, hip, knee)
  double mu;
  double f_min, f_max;  // normal-force bounds of a foot in contact, N
};

// The QP's numbers of a Table I parameter set (default config::kVmc).
GrfQpWeights grfQpWeights(const config::VmcParams& vmc = config::kVmc);

// The constant constraint matrix A (pyramid and normal rows).
void setGrfConstraintMatrix(const GrfQpWeights& w, GrfQpProblem& p);
// lb/ub for the given contact pattern.
void setGrfBounds(const GrfQpWeights& w, const bool contact[4], GrfQpProblem& p);
// H and g. r_world[i]: foot i minus the body origin, world axes; J_body[i]:
// foot i's Jacobian in the body frame; R world<-body; N the desired wrench.
void setGrfCost(const GrfQpWeights& w, const Mat3& R, const Vec3 r_world[4], const Mat3 J_body[4],
                const bool contact[4], const Vec6& N, GrfQpProblem& p);

// M (6x12) and M f, for tests and for the achieved wrench.
Mat6x12 wrenchMap(const Vec3 r_world[4]);
Vec6 wrenchOf(const Vec3 r_world[4], const Vec12& f);

// Largest violation (N, >= 0) of the 20 rows by f for this contact pattern.
double coneViolation(const GrfQpWeights& w, const bool contact[4], const Vec12& f);
// Projects f into the rows exactly: fz clamped into its bounds, then fx, fy
// clamped into +-mu fz; swing feet set to zero.
void clipIntoCone(const GrfQpWeights& w, const bool contact[4], Vec12& f);
// Fallback when the QP fails: the desired force N_force split evenly over the
// feet in contact (no moment), then clipped into the cone.
void fallbackForces(const GrfQpWeights& w, const bool contact[4], const Vec6& N, Vec12& f);

}  // namespace omnileap::vmc
