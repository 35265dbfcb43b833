// The contact law alone (hil/sim/contact_model.hpp): closed-form forces of
// single evaluations, and a block pushed over the ground integrated with a
// small step, whose stick/slide behaviour is Coulomb's law.
#include <gtest/gtest.h>

#include <cmath>

#include "hil/sim/contact_model.hpp"

using omnileap::Vec3;
using omnileap::config::SimContactParams;
using omnileap::hil::ContactPointState;
using omnileap::hil::ContactResult;
using omnileap::hil::groundContact;

namespace {
const SimContactParams kLaw{4.0e4, 250.0, 3.0e4, 200.0, 0.6};
}

TEST(ContactLaw, NoForceAboveGround) {
  ContactPointState st;
  st.in_contact = true;
  const ContactResult r = groundContact(kLaw, Vec3(0.1, 0.2, 0.001), Vec3(1, 2, -3), 0.0, st);
  EXPECT_FALSE(r.in_contact);
  EXPECT_EQ(r.force, Vec3::Zero());
  EXPECT_FALSE(st.in_contact);  // touching down again re-anchors
}

TEST(ContactLaw, NormalSpringDamperByHand) {
  ContactPointState st;
  // 1 mm deep, sinking at 0.1 m/s: fn = 4e4 * 1e-3 + 250 * 0.1 = 65 N.
  const ContactResult r = groundContact(kLaw, Vec3(0.3, -0.2, -1e-3), Vec3(0, 0, -0.1), 0.0, st);
  EXPECT_TRUE(r.in_contact);
  EXPECT_NEAR(r.force.z(), 65.0, 1e-12);
  // Touchdown anchors the tangential spring at the point: no tangential force.
  EXPECT_NEAR(r.force.x(), 0.0, 1e-12);
  EXPECT_NEAR(r.force.y(), 0.0, 1e-12);
  EXPECT_NEAR(st.anchor.x(), 0.3, 1e-15);
  EXPECT_NEAR(st.anchor.y(), -0.2, 1e-15);
  EXPECT_NEAR(r.friction_margin, 0.6 * 65.0, 1e-12);
  // A radius lifts the contact surface: centre 1 mm above ground, radius 2 mm.
  ContactPointState st2;
  const ContactResult s = groundContact(kLaw, Vec3(0, 0, 1e-3), Vec3::Zero(), 2e-3, st2);
  EXPECT_NEAR(s.force.z(), 40.0, 1e-12);
}

TEST(ContactLaw, NormalForceNeverPulls) {
  ContactPointState st;
  // 0.1 mm deep but leaving at 1 m/s: 4 - 250 < 0 -> 0, not a pull.
  const ContactResult r = groundContact(kLaw, Vec3(0, 0, -1e-4), Vec3(0, 0, 1.0), 0.0, st);
  EXPECT_TRUE(r.in_contact);
  EXPECT_EQ(r.force.z(), 0.0);
}

TEST(ContactLaw, TangentialSpringThenCoulombCap) {
  ContactPointState st;
  groundContact(kLaw, Vec3(0, 0, -1e-3), Vec3::Zero(), 0.0, st);  // touchdown at the origin
  // 0.5 mm along x from the anchor, at rest: ft = -3e4 * 5e-4 = -15 N < mu fn = 24 N.
  ContactResult r = groundContact(kLaw, Vec3(5e-4, 0, -1e-3), Vec3::Zero(), 0.0, st);
  EXPECT_NEAR(r.force.x(), -15.0, 1e-12);
  EXPECT_FALSE(r.sliding);
  EXPECT_NEAR(r.friction_margin, 24.0 - 15.0, 1e-12);
  // 3 mm along (3, 4)/5: trial 90 N > 24 N -> capped at 24 N along -(3, 4)/5.
  r = groundContact(kLaw, Vec3(1.8e-3, 2.4e-3, -1e-3), Vec3::Zero(), 0.0, st);
  EXPECT_TRUE(r.sliding);
  EXPECT_NEAR(r.force.x(), -24.0 * 0.6, 1e-9);
  EXPECT_NEAR(r.force.y(), -24.0 * 0.8, 1e-9);
  EXPECT_NEAR(r.friction_margin, 0.0, 1e-12);
  // The anchor followed: 24 N / 3e4 = 0.8 mm behind the point.
  EXPECT_NEAR((Vec3(1.8e-3, 2.4e-3, 0) - st.anchor).norm(), 0.8e-3, 1e-12);
}

// A 1 kg block pressed on the ground with N and pushed along x with F.
struct Block {
  double x = 0, z = 0, vx = 0, vz = 0;
  double friction = 0, normal = 0;
};

Block pushBlock(double N, double F, double T) {
  const double m = 1.0, dt = 1e-5;
  Block b;
  b.z = -N / kLaw.normal_stiffness;  // start at the static depth
  ContactPointState st;
  const int n = static_cast<int>(std::lround(T / dt));
  for (int i = 0; i < n; ++i) {
    const ContactResult r = groundContact(kLaw, Vec3(b.x, 0, b.z), Vec3(b.vx, 0, b.vz), 0.0, st);
    b.friction = r.force.x();
    b.normal = r.force.z();
    b.vx += dt * (F + r.force.x()) / m;
    b.vz += dt * (r.force.z() - N) / m;
    b.x += dt * b.vx;
    b.z += dt * b.vz;
  }
  return b;
}

TEST(ContactLaw, BlockSticksBelowMuN) {
  const double N = 50.0, mu = kLaw.mu;
  // Half the limit: the start-up overshoot (damping ratio 0.58, ~11 %) stays
  // below the cap, so the block ends exactly at the spring's deflection F / k_t.
  Block b = pushBlock(N, 0.5 * mu * N, 1.0);
  EXPECT_NEAR(b.friction, -0.5 * mu * N, 1e-6 * N);
  EXPECT_NEAR(b.x, 0.5 * mu * N / kLaw.tangential_stiffness, 1e-9);
  EXPECT_NEAR(b.vx, 0.0, 1e-9);
  EXPECT_NEAR(b.normal, N, 1e-6 * N);
  // 90 % of the limit: the overshoot may slip a little at the start, but
  // once settled the block stays put (stiction, no creep): the same
  // position after 0.5 s and after 1 s.
  const Block b1 = pushBlock(N, 0.9 * mu * N, 0.5), b2 = pushBlock(N, 0.9 * mu * N, 1.0);
  EXPECT_NEAR(b2.friction, -0.9 * mu * N, 1e-6 * N);
  EXPECT_NEAR(b1.x, b2.x, 1e-9);
  EXPECT_LT(b2.x, 2.0 * mu * N / kLaw.tangential_stiffness);
}

TEST(ContactLaw, BlockSlidesAboveMuNWithFrictionMuN) {
  const double N = 50.0, mu = kLaw.mu, F = 1.5 * mu * N, T = 1.0;
  const Block b = pushBlock(N, F, T);
  // Sliding: friction is exactly mu N backwards, the block accelerates at
  // (F - mu N) / m; the spring's start-up costs at most its deflection
  // mu N / k_t = 1 mm of travel and a few ms.
  EXPECT_NEAR(b.friction, -mu * N, 1e-6 * mu * N);
  const double a = (F - mu * N) / 1.0;
  EXPECT_NEAR(b.vx, a * T, 0.01 * a * T);
  EXPECT_NEAR(b.x, 0.5 * a * T * T, 0.01 * 0.5 * a * T * T);
}
