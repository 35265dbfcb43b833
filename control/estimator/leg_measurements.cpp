#include "control/estimator/leg_measurements.hpp"

#include <Eigen/LU>
#include <cmath>

#include "control/kinematics/leg_kinematics.hpp"

namespace omnileap::est {

void measureLegs(const SensorData& s, LegMeasurement out[kNumLegs]) {
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const kin::LegParams lp = kin::legParams(leg);
    const Vec3 q = s.joints.q.segment<3>(3 * leg);
    Vec3 p_leg;
    Mat3 J;
    kin::footPositionAndJacobian(lp, q, p_leg, J);
    LegMeasurement& m = out[leg];
    m.foot_body = lp.abad_location + p_leg;
    m.foot_vel_body = J * s.joints.qd.segment<3>(3 * leg);
    // Static balance of the leg: tau = -J^T f (f the ground's force on the
    // foot), so f = -J^-T tau. A straight leg makes J^T singular and the
    // force unobservable: report zero rather than a huge number.
    const Mat3 Jt = J.transpose();
    m.force_body.setZero();
    if (std::abs(Jt.determinant()) > 1e-6) m.force_body = -(Jt.inverse() * s.joints.tau.segment<3>(3 * leg));
  }
}

}  // namespace omnileap::est
